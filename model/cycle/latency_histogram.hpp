#pragma once
// Latencies in cycles as a log-linear histogram, so a run of any length keeps a few hundred KiB of
// them: exact below 2048 cycles, above that within one part in 1024 (the value's top 11 bits).
#include <cstdint>
#include <vector>

namespace threefold::model {

class LatencyHistogram {
 public:
  void add(uint64_t latency_cycles);
  uint64_t count() const { return count_; }
  uint64_t max_cycles() const { return max_cycles_; }
  // The value of rank floor(q * (count - 1)) in sorted order, as its bucket's lowest value
  // (exact below 2048); count() must not be 0.
  uint64_t quantile_cycles(double q) const;

 private:
  std::vector<uint64_t> buckets_;
  uint64_t count_ = 0, max_cycles_ = 0;
};

}  // namespace threefold::model
