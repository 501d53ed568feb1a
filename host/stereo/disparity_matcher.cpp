#include "stereo/disparity_matcher.hpp"

#include <algorithm>
#include <cstdlib>

namespace threefold {
namespace {

// One build under ThreadSanitizer: it instruments the ifunc resolver target_clones makes, and
// the dynamic linker runs that before TSan is initialised (every program crashed at load).
#if defined(__SANITIZE_THREAD__)
#define THREEFOLD_CLONES_FOR_AVX2
#else
#define THREEFOLD_CLONES_FOR_AVX2 __attribute__((target_clones("avx2", "default")))
#endif

// sad[d] += |ll - lr[d]| for d in 0..n-1; built for AVX2 and for the baseline, picked at run time.
THREEFOLD_CLONES_FOR_AVX2 void accumulate_sad(uint32_t* __restrict sad,
                                              const int32_t* __restrict lr, int32_t ll, int n) {
  for (int d = 0; d < n; ++d) sad[d] += static_cast<uint32_t>(std::abs(ll - lr[d]));
}

}  // namespace

DisparityMatcher::DisparityMatcher(const StereoParams& params)
    : params_(params),
      // x + dx - d reaches -(B + D - 1) on the left, x + dx reaches W - 1 + B on the right.
      border_x_left_(params.block_radius + params.disparities - 1),
      border_x_right_(params.block_radius),
      border_y_(params.block_radius),
      padded_width_(params.width + border_x_left_ + border_x_right_),
      padded_height_(params.height + 2 * border_y_),
      left_(static_cast<size_t>(padded_width_) * padded_height_, 0),
      right_mirrored_(left_.size(), 0),
      sad_(static_cast<size_t>(params.disparities), 0) {}

size_t DisparityMatcher::mirrored_index(int x, int y) const {
  return index(padded_width_ - 1 - (x + border_x_left_), y + border_y_);
}

bool DisparityMatcher::push(const PixelEvent& level, DisparityEvent& out) {
  if (level.camera == Camera::right) {
    right_mirrored_[mirrored_index(level.x, level.y)] = level.value;
    return false;
  }
  left_at(level.x, level.y) = level.value;
  const int b = params_.block_radius;
  const int n = params_.disparities;
  std::fill(sad_.begin(), sad_.end(), 0u);
  for (int dy = -b; dy <= b; ++dy) {
    for (int dx = -b; dx <= b; ++dx) {
      const int x = level.x + dx, y = level.y + dy;
      const int32_t ll = left_at(x, y);
      // LR at x - d for d = 0..n-1 is ascending in the mirrored frame from column of x.
      accumulate_sad(sad_.data(), &right_mirrored_[mirrored_index(x, y)], ll, n);
    }
  }
  int best = 0;
  for (int d = 1; d < n; ++d)
    if (sad_[d] < sad_[best]) best = d;
  out = DisparityEvent{level.t_us, level.x, level.y, static_cast<uint16_t>(best), sad_[best]};
  return true;
}

}  // namespace threefold
