#pragma once
// The event every reader produces and every writer consumes.
#include <cstdint>
#include <string_view>

namespace threefold {

enum class Camera : uint8_t { left = 0, right = 1 };

constexpr std::string_view camera_name(Camera camera) {
  return camera == Camera::left ? "left" : "right";
}

struct Event {
  int64_t t_us = 0;
  uint16_t x = 0;
  uint16_t y = 0;
  int8_t polarity = 1;  // +1 or -1
  Camera camera = Camera::left;

  friend bool operator==(const Event&, const Event&) = default;
};

// Canonical merged order (DESIGN 2.1): by time, left before right on equal time.
constexpr bool canonical_before(const Event& a, const Event& b) {
  return a.t_us < b.t_us || (a.t_us == b.t_us && a.camera < b.camera);
}

}  // namespace threefold
