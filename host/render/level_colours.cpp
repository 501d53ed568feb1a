#include "render/level_colours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace threefold {
namespace {

uint8_t channel(double from, double to, double t) {
  return uint8_t(std::lround(from + (to - from) * t));
}

}  // namespace

Rgb level_colour(int level, int max_level) {
  if (level == 0 || max_level <= 0) return {0, 0, 0};
  // sqrt: the small levels most pixels hold stay visible beside the few large ones.
  const double t = std::sqrt(std::min(1.0, double(std::abs(level)) / max_level));
  if (level > 0)  // dark orange (96, 32, 0) to yellow-white (255, 240, 160)
    return {channel(96, 255, t), channel(32, 240, t), channel(0, 160, t)};
  // dark blue (0, 24, 96) to cyan-white (160, 240, 255)
  return {channel(0, 160, t), channel(24, 240, t), channel(96, 255, t)};
}

}  // namespace threefold
