#pragma once
// The parameters of DESIGN 2.2-2.4 for the host side; defaults from the kernels' shared header.
#include <cstdint>

#include "io/event.hpp"

extern "C" {
#include "stereo/stereo_config.h"
}

namespace threefold {

struct StereoParams {
  int width = IMG_W;
  int height = IMG_H;
  int64_t deadline_us = DEADLINE_US;
  int block_radius = BLOCK_RADIUS;
  int disparities = NUM_DISPARITIES;
};

// An aggregated or level event: a pixel of one camera with a signed value at a time.
struct PixelEvent {
  int64_t t_us = 0;
  uint16_t x = 0;
  uint16_t y = 0;
  int32_t value = 0;
  Camera camera = Camera::left;
  friend bool operator==(const PixelEvent&, const PixelEvent&) = default;
};

struct DisparityEvent {
  int64_t t_us = 0;
  uint16_t x = 0;
  uint16_t y = 0;
  uint16_t disparity = 0;
  uint32_t sad = 0;
  friend bool operator==(const DisparityEvent&, const DisparityEvent&) = default;
};

}  // namespace threefold
