#pragma once
// The disparity stage (DESIGN 2.4): the latest level frame of each camera; each left level event
// computes SAD(d) for d in 0..D-1 over a (2B+1)^2 window and emits the smallest d of minimal SAD.
// Frames are stored with a zero border so that "outside the frame reads as 0" needs no branches,
// and the right frame is stored mirrored so that the D candidates of one window pixel are
// contiguous in memory and the SAD vectorises over d.
#include <cstdint>
#include <vector>

#include "stereo/stereo_params.hpp"

namespace threefold {

class DisparityMatcher {
 public:
  explicit DisparityMatcher(const StereoParams& params);

  // A right level event updates LR and returns false; a left one updates LL, matches and
  // returns true with the result in `out`.
  bool push(const PixelEvent& level, DisparityEvent& out);

 private:
  int32_t& left_at(int x, int y) { return left_[index(x + border_x_left_, y + border_y_)]; }
  size_t index(int px, int py) const { return static_cast<size_t>(py) * padded_width_ + px; }
  // Mirrored right frame: column X holds right-frame x = padded_width - 1 - X - border_x_left.
  size_t mirrored_index(int x, int y) const;

  StereoParams params_;
  int border_x_left_, border_x_right_, border_y_;
  int padded_width_, padded_height_;
  std::vector<int32_t> left_, right_mirrored_;
  std::vector<uint32_t> sad_;
};

}  // namespace threefold
