#include "cycle/depth_search.hpp"

#include <stdexcept>

namespace threefold::model {
namespace {

// Smallest depth in [low, high] for which `good` holds, given that it holds at `high` and, once
// it holds, holds for every deeper channel (a deeper FIFO never blocks a write sooner).
int smallest(int low, int high, const std::function<bool(int)>& good) {
  while (low < high) {
    const int middle = low + (high - low) / 2;
    if (good(middle))
      high = middle;
    else
      low = middle + 1;
  }
  return high;
}

}  // namespace

std::vector<ChannelDepths> search_depths(const DepthTrial& trial,
                                         const std::map<std::string, int>& declared_depths,
                                         int max_depth, double throughput_fraction) {
  std::vector<ChannelDepths> results;
  for (const auto& [channel, declared] : declared_depths) {
    ChannelDepths r;
    r.channel = channel;
    r.declared_depth = declared;
    std::map<std::string, std::optional<uint64_t>> memo;
    auto run = [&](int depth) {
      const std::string key = std::to_string(depth);
      if (const auto found = memo.find(key); found != memo.end()) return found->second;
      std::map<std::string, int> depths = declared_depths;
      depths[r.channel] = depth;  // clang 15 cannot capture a structured binding
      ++r.trials;
      return memo[key] = trial(depths);
    };
    const auto unbounded = run(max_depth);
    if (!unbounded) {
      results.push_back(r);
      continue;
    }
    r.unbounded_cycles = *unbounded;
    r.deadlock_free_depth = smallest(1, max_depth, [&](int d) { return run(d).has_value(); });
    const double target_cycles = double(*unbounded) / throughput_fraction;
    r.throughput_depth = smallest(*r.deadlock_free_depth, max_depth, [&](int d) {
      const auto cycles = run(d);
      return cycles && double(*cycles) <= target_cycles;
    });
    results.push_back(r);
  }
  return results;
}

}  // namespace threefold::model
