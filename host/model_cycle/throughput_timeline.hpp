#pragma once
// Input and disparity events per bin of modelled time, in bounded memory: when a run outgrows
// max_bins, neighbouring bins merge in pairs and the bin width doubles, so a stream of any length
// keeps its whole timeline, at a coarser step the longer it runs.
#include <array>
#include <cstdint>
#include <vector>

#include "model_cycle/timing_report.hpp"

namespace threefold::model {

class ThroughputTimeline {
 public:
  // 16,384 bins: 16 s of modelled time at the default 1 ms before the first widening.
  static constexpr size_t default_max_bins = 16384;
  explicit ThroughputTimeline(double bin_us, size_t max_bins = default_max_bins);

  void add_input(double t_us, uint64_t events) { counts(t_us)[input] += events; }
  void add_disparity(double t_us) { ++counts(t_us)[disparity]; }

  double bin_us() const { return bin_us_; }
  double requested_bin_us() const { return requested_bin_us_; }
  // From time 0 to the last bin with an event; empty bins included.
  std::vector<TimelineBin> bins() const;

 private:
  enum Count { input = 0, disparity = 1 };
  std::array<uint64_t, 2>& counts(double t_us);
  void widen();

  double requested_bin_us_, bin_us_;
  size_t max_bins_;
  std::vector<std::array<uint64_t, 2>> counts_;  // input, disparity events per bin
};

}  // namespace threefold::model
