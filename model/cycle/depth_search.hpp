#pragma once
// Channel depth search (DESIGN 4.3): per channel, the smallest depth that runs a stream without
// deadlock, and the smallest that reaches 99% of the throughput of an unbounded channel. The
// other channels keep their declared depths while one is searched.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace threefold::model {

// One model run with the given depth overrides: its cycles, or nullopt when it deadlocks.
using DepthTrial = std::function<std::optional<uint64_t>(const std::map<std::string, int>&)>;

struct ChannelDepths {
  std::string channel;
  int declared_depth = 0;
  std::optional<int> deadlock_free_depth;  // nullopt: deadlocks even at max_depth
  std::optional<int> throughput_depth;     // reaches `throughput_fraction` of unbounded
  uint64_t unbounded_cycles = 0;           // at max_depth
  int trials = 0;
};

std::vector<ChannelDepths> search_depths(const DepthTrial& trial,
                                         const std::map<std::string, int>& declared_depths,
                                         int max_depth = 1 << 16,
                                         double throughput_fraction = 0.99);

}  // namespace threefold::model
