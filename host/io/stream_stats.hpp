#pragma once
// What `threefold info` reports about a stream, accumulated chunk by chunk.
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "io/event.hpp"

namespace threefold {

struct CameraStats {
  static constexpr int64_t peak_window_us = 1000;

  uint64_t events = 0;
  uint64_t positive = 0;
  int64_t first_t_us = std::numeric_limits<int64_t>::max();
  int64_t last_t_us = std::numeric_limits<int64_t>::min();
  int max_x = -1, max_y = -1;
  int min_x = std::numeric_limits<int>::max(), min_y = std::numeric_limits<int>::max();
  uint64_t peak_window_events = 0;
  int64_t peak_window_start_us = 0;

  void add(const Event& e);
  double span_us() const { return events ? static_cast<double>(last_t_us - first_t_us) : 0.0; }
  double mean_rate_ev_per_s() const;
  double peak_rate_ev_per_s() const;

 private:
  int64_t window_ = std::numeric_limits<int64_t>::min();
  uint64_t window_events_ = 0;
};

struct StreamStats {
  CameraStats all;
  std::array<CameraStats, 2> per_camera;
  void add(std::span<const Event> events);
};

// Events per time bin, for plots of the rate over time (the paper's Figure 6).
class RateTimeline {
 public:
  explicit RateTimeline(int64_t bin_us) : bin_us_(bin_us) {}
  void add(std::span<const Event> events);
  int64_t bin_us() const { return bin_us_; }
  int64_t first_bin_start_us() const { return first_bin_ * bin_us_; }
  // counts[k] holds the events of [first_bin_start + k*bin, first_bin_start + (k+1)*bin), per
  // camera.
  const std::vector<std::array<uint64_t, 2>>& counts() const { return counts_; }

 private:
  int64_t bin_us_;
  int64_t first_bin_ = 0;
  bool started_ = false;
  std::vector<std::array<uint64_t, 2>> counts_;
};

}  // namespace threefold
