#include "designs/device_time.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "stereo/stereo_config.h"

namespace threefold {

namespace {
constexpr int64_t epoch_us = DEVICE_EPOCH_US;
constexpr int64_t half_epoch_us = epoch_us / 2;
}  // namespace

int64_t max_event_gap_us(int64_t deadline_us) { return (half_epoch_us - deadline_us) / 3; }

int32_t device_time(int64_t t_us) { return int32_t(t_us % epoch_us + epoch_us); }

DeviceTimeWindow::DeviceTimeWindow(int64_t deadline_us)
    : max_gap_us_(max_event_gap_us(deadline_us)) {
  if (deadline_us < 0 || max_gap_us_ < deadline_us)
    throw std::runtime_error(fmt::format(
        "a deadline of {} us does not fit the kernels' epochs of device time (0 .. {} us)",
        deadline_us, half_epoch_us / 4));
}

void DeviceTimeWindow::check(const Event& e) {
  const uint64_t i = index_++;
  if (e.t_us < 0)
    throw std::runtime_error(fmt::format(
        "event {}: timestamp {} us is negative: the kernels take times from 0", i, e.t_us));
  const size_t c = e.camera == Camera::left ? 0 : 1;
  if (last_us_[c] >= 0 && e.t_us - last_us_[c] > max_gap_us_)
    throw std::runtime_error(fmt::format(
        "events {} and {} of the {} camera ({} us and {} us) are {} us apart: the kernels' "
        "epochs of device time allow at most {} us of silence per camera (split the recording "
        "there, or run the software design)",
        last_index_[c], i, camera_name(e.camera), last_us_[c], e.t_us, e.t_us - last_us_[c],
        max_gap_us_));
  if (first_us_[c] < 0) first_us_[c] = e.t_us;
  last_us_[c] = e.t_us;
  last_index_[c] = i;
}

void check_device_time_window(std::span<const Event> events, int64_t deadline_us) {
  DeviceTimeWindow window(deadline_us);
  for (const Event& e : events) window.check(e);
}

DeviceTimeUnwrapper::DeviceTimeUnwrapper(std::span<const Event> events) {
  std::array<bool, 2> seen{};
  for (const Event& e : events) {
    const size_t c = e.camera == Camera::left ? 0 : 1;
    if (!seen[c]) previous_us_[c] = e.t_us;
    seen[c] = true;
    if (seen[0] && seen[1]) break;
  }
}

int64_t DeviceTimeUnwrapper::full_time(Camera camera, int32_t device_t) {
  int64_t& previous = previous_us_[camera == Camera::left ? 0 : 1];
  // The step from the previous time, modulo an epoch, within half an epoch either way.
  int64_t step = ((int64_t(device_t) - previous) % epoch_us + epoch_us) % epoch_us;
  if (step > half_epoch_us) step -= epoch_us;
  previous += step;
  return previous;
}

}  // namespace threefold
