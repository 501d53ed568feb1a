#pragma once
// The seed designs' kernels keep times as 32-bit ints, in epochs of DEVICE_EPOCH_US
// (kernels/stereo/stereo_config.h): the host sends t mod E + E, and a kernel whose camera enters
// its next epoch moves that camera's stored times back by one (deadline_scan.h), so a recording
// of any length runs with the seed's comparisons. What comes back is a full time modulo E; the
// host recovers it from the previous full time of the same camera. That holds while one camera's
// events are never further apart than max_event_gap_us: a stream with a longer silence is
// refused before it runs.
#include <array>
#include <cstdint>
#include <span>

#include "io/event.hpp"

namespace threefold {

// An output time is recovered within half an epoch of the previous one of its camera; an expiry
// batch spreads over one gap, and the next batch comes at most two gaps and a deadline later.
int64_t max_event_gap_us(int64_t deadline_us);

int32_t device_time(int64_t t_us);

// The check, event by event, for a stream read in chunks. check() throws std::runtime_error
// naming the event (index, camera, time) when a time is negative or when one camera's
// consecutive events are further apart than max_event_gap_us(deadline_us); the constructor
// throws when the deadline is too long.
class DeviceTimeWindow {
 public:
  explicit DeviceTimeWindow(int64_t deadline_us);
  void check(const Event& e);
  // Each camera's first time (-1 while it has none): where DeviceTimeUnwrapper starts.
  const std::array<int64_t, 2>& first_us() const { return first_us_; }

 private:
  int64_t max_gap_us_;
  std::array<int64_t, 2> first_us_{-1, -1}, last_us_{-1, -1};
  std::array<uint64_t, 2> last_index_{};
  uint64_t index_ = 0;
};

// The same over a whole stream in memory.
void check_device_time_window(std::span<const Event> events, int64_t deadline_us);

// Full times of the device's output events, camera by camera, in the order they come back.
class DeviceTimeUnwrapper {
 public:
  explicit DeviceTimeUnwrapper(std::span<const Event> events);  // starts at each camera's first
  explicit DeviceTimeUnwrapper(const std::array<int64_t, 2>& first_us) : previous_us_(first_us) {}
  int64_t full_time(Camera camera, int32_t device_t);

 private:
  std::array<int64_t, 2> previous_us_{};
};

}  // namespace threefold
