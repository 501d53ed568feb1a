#pragma once
// Per kernel, its busy and stalled cycles in each bin of modelled time, in bounded memory: when
// a run outgrows max_bins, neighbouring bins merge in pairs and the bin width doubles (for every
// kernel at once, so their bins stay aligned). What is neither is idle.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace threefold::model {

class ActivityTimeline {
 public:
  static constexpr size_t default_max_bins = 4096;
  enum Kind { busy = 0, stalled = 1 };

  explicit ActivityTimeline(uint64_t bin_cycles, size_t max_bins = default_max_bins);

  // Cycles [from, to) of `kernel` (an index; kernels are added as they appear).
  void add(size_t kernel, Kind kind, uint64_t from_cycle, uint64_t to_cycle);
  uint64_t bin_cycles() const { return bin_cycles_; }
  // The kernel's bins from cycle 0 to its last active one: {busy, stalled} cycles each.
  const std::vector<std::array<uint64_t, 2>>& bins(size_t kernel) const;

 private:
  void widen();

  uint64_t bin_cycles_;
  size_t max_bins_;
  std::vector<std::vector<std::array<uint64_t, 2>>> kernels_;
};

}  // namespace threefold::model
