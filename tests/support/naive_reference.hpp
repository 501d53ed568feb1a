#pragma once
// The contract of DESIGN 2.2 and 2.4 written as literally as possible (full-frame scans, bounds
// checks everywhere): slow, obviously right, and the oracle for the fast implementations.
#include <vector>

#include "stereo/stereo_params.hpp"

namespace threefold::test {

class NaiveAggregator {
 public:
  NaiveAggregator(int w, int h, int64_t deadline, Camera camera)
      : w_(w),
        h_(h),
        deadline_(deadline),
        camera_(camera),
        acc_(size_t(w) * h),
        last_(size_t(w) * h),
        occupied_(size_t(w) * h, false) {}
  void push(const Event& e, std::vector<PixelEvent>& out) {
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        const size_t i = size_t(y) * w_ + x;
        if (occupied_[i] && last_[i] < e.t_us - deadline_) {
          out.push_back({last_[i], uint16_t(x), uint16_t(y), acc_[i], camera_});
          occupied_[i] = false;
        }
      }
    const size_t i = size_t(e.y) * w_ + e.x;
    if (!occupied_[i]) acc_[i] = 0;
    acc_[i] += e.polarity;
    last_[i] = e.t_us;
    occupied_[i] = true;
  }
  void flush(std::vector<PixelEvent>& out) {
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        const size_t i = size_t(y) * w_ + x;
        if (occupied_[i]) out.push_back({last_[i], uint16_t(x), uint16_t(y), acc_[i], camera_});
        occupied_[i] = false;
      }
  }

 private:
  int w_, h_;
  int64_t deadline_;
  Camera camera_;
  std::vector<int32_t> acc_;
  std::vector<int64_t> last_;
  std::vector<bool> occupied_;
};

// SAD disparity on explicit frames, outside reading as 0.
inline DisparityEvent naive_disparity(const std::vector<int32_t>& left,
                                      const std::vector<int32_t>& right, const StereoParams& p,
                                      int64_t t, int x, int y) {
  auto at = [&](const std::vector<int32_t>& f, int xx, int yy) {
    return (xx < 0 || yy < 0 || xx >= p.width || yy >= p.height) ? 0 : f[size_t(yy) * p.width + xx];
  };
  uint32_t best_sad = ~0u;
  int best = 0;
  for (int d = 0; d < p.disparities; ++d) {
    uint32_t sad = 0;
    for (int dy = -p.block_radius; dy <= p.block_radius; ++dy)
      for (int dx = -p.block_radius; dx <= p.block_radius; ++dx)
        sad += uint32_t(std::abs(at(left, x + dx, y + dy) - at(right, x + dx - d, y + dy)));
    if (sad < best_sad) {
      best_sad = sad;
      best = d;
    }
  }
  return {t, uint16_t(x), uint16_t(y), uint16_t(best), best_sad};
}

}  // namespace threefold::test
