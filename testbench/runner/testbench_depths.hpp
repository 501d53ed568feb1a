#pragma once
// `depths --testbench`: per channel of a user's kernel file, the smallest depth that runs the
// testbench on the cycle model without deadlock, and the smallest that reaches a fraction of
// the throughput of an unbounded channel (model/cycle/depth_search.hpp). One timed build
// serves every trial.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cycle/depth_search.hpp"
#include "file/testbench_file.hpp"

namespace threefold::model {
struct SdkProgram;
}

namespace threefold::testbench {

struct TestbenchDepths {
  std::map<std::string, int> declared;     // every channel element, as the model sizes it
  std::optional<uint64_t> declared_cycles;  // nullopt: deadlocks as declared
  std::vector<model::ChannelDepths> channels;
};

// `on_trial` (optional) sees each trial's depths, for progress.
TestbenchDepths search_testbench_depths(
    Testbench& testbench, const model::SdkProgram& program, int max_depth, double fraction,
    const std::function<void(const std::map<std::string, int>&)>& on_trial = {});

}  // namespace threefold::testbench
