#include "io/stream_stats.hpp"

#include <algorithm>

namespace threefold {
namespace {
int64_t floor_div(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }
}  // namespace

void CameraStats::add(const Event& e) {
  ++events;
  positive += e.polarity > 0;
  first_t_us = std::min(first_t_us, e.t_us);
  last_t_us = std::max(last_t_us, e.t_us);
  max_x = std::max(max_x, int{e.x});
  max_y = std::max(max_y, int{e.y});
  min_x = std::min(min_x, int{e.x});
  min_y = std::min(min_y, int{e.y});
  const int64_t window = floor_div(e.t_us, peak_window_us);
  if (window != window_) {
    window_ = window;
    window_events_ = 0;
  }
  if (++window_events_ > peak_window_events) {
    peak_window_events = window_events_;
    peak_window_start_us = window * peak_window_us;
  }
}

double CameraStats::mean_rate_ev_per_s() const {
  const double span = span_us();
  return span > 0 ? static_cast<double>(events) * 1e6 / span : 0.0;
}

double CameraStats::peak_rate_ev_per_s() const {
  return static_cast<double>(peak_window_events) * 1e6 / static_cast<double>(peak_window_us);
}

void StreamStats::add(std::span<const Event> events) {
  for (const Event& e : events) {
    all.add(e);
    per_camera[static_cast<size_t>(e.camera)].add(e);
  }
}

void RateTimeline::add(std::span<const Event> events) {
  for (const Event& e : events) {
    const int64_t bin = floor_div(e.t_us, bin_us_);
    if (!started_) {
      first_bin_ = bin;
      started_ = true;
    }
    if (bin < first_bin_) {  // only when cameras are fed unmerged
      counts_.insert(counts_.begin(), static_cast<size_t>(first_bin_ - bin), {0, 0});
      first_bin_ = bin;
    }
    const size_t index = static_cast<size_t>(bin - first_bin_);
    if (index >= counts_.size()) counts_.resize(index + 1, {0, 0});
    ++counts_[index][static_cast<size_t>(e.camera)];
  }
}

}  // namespace threefold
