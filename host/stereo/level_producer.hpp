#pragma once
// Level production of both cameras (DESIGN 2.3): L[y][x] += a, then emit (t, x, y, L[y][x]).
#include <array>
#include <vector>

#include "stereo/stereo_params.hpp"

namespace threefold {

class LevelProducer {
 public:
  LevelProducer(int width, int height)
      : width_(width),
        levels_{std::vector<int32_t>(static_cast<size_t>(width) * height, 0),
                std::vector<int32_t>(static_cast<size_t>(width) * height, 0)} {}

  PixelEvent push(const PixelEvent& aggregated) {
    int32_t& level = levels_[static_cast<size_t>(aggregated.camera)]
                            [static_cast<size_t>(aggregated.y) * width_ + aggregated.x];
    level += aggregated.value;
    PixelEvent out = aggregated;
    out.value = level;
    return out;
  }

 private:
  int width_;
  std::array<std::vector<int32_t>, 2> levels_;
};

}  // namespace threefold
