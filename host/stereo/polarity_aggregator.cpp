#include "stereo/polarity_aggregator.hpp"

#include <algorithm>

namespace threefold {
namespace {
constexpr int32_t empty_mark = -2;
constexpr int32_t none = -1;
}  // namespace

PolarityAggregator::PolarityAggregator(int width, int height, int64_t deadline_us, Camera camera)
    : width_(width),
      deadline_us_(deadline_us),
      camera_(camera),
      acc_(static_cast<size_t>(width) * height, 0),
      last_us_(acc_.size(), 0),
      prev_(acc_.size(), empty_mark),
      next_(acc_.size(), empty_mark) {}

void PolarityAggregator::unlink(int32_t pixel) {
  const int32_t p = prev_[pixel], n = next_[pixel];
  (p == none ? head_ : next_[p]) = n;
  (n == none ? tail_ : prev_[n]) = p;
  prev_[pixel] = next_[pixel] = empty_mark;
}

void PolarityAggregator::append_to_tail(int32_t pixel) {
  prev_[pixel] = tail_;
  next_[pixel] = none;
  (tail_ == none ? head_ : next_[tail_]) = pixel;
  tail_ = pixel;
}

void PolarityAggregator::emit_sorted(std::vector<int32_t>& pixels, std::vector<PixelEvent>& out) {
  std::sort(pixels.begin(), pixels.end());
  for (int32_t pixel : pixels) {
    out.push_back(PixelEvent{last_us_[pixel], static_cast<uint16_t>(pixel % width_),
                             static_cast<uint16_t>(pixel / width_), acc_[pixel], camera_});
    acc_[pixel] = 0;
  }
  counts_.held_pixels -= pixels.size();
  pixels.clear();
}

void PolarityAggregator::push(const Event& e, std::vector<PixelEvent>& out) {
  const int64_t threshold = e.t_us - deadline_us_;
  while (head_ != none && last_us_[head_] < threshold) {
    expired_.push_back(head_);
    unlink(head_);
  }
  if (!expired_.empty()) {
    counts_.expired_pixels += expired_.size();
    emit_sorted(expired_, out);
  }

  ++counts_.in_events;
  const int32_t pixel = e.y * width_ + e.x;
  if (prev_[pixel] == empty_mark) {
    acc_[pixel] = 0;
    ++counts_.held_pixels;
  } else if (tail_ != pixel) {
    unlink(pixel);
    ++counts_.merged_events;
  } else {
    acc_[pixel] += e.polarity;  // already newest: stays at the tail
    last_us_[pixel] = e.t_us;
    ++counts_.merged_events;
    return;
  }
  acc_[pixel] += e.polarity;
  last_us_[pixel] = e.t_us;
  append_to_tail(pixel);
}

void PolarityAggregator::flush(std::vector<PixelEvent>& out) {
  for (int32_t pixel = head_; pixel != none; pixel = next_[pixel]) expired_.push_back(pixel);
  for (int32_t pixel : expired_) prev_[pixel] = next_[pixel] = empty_mark;
  head_ = tail_ = none;
  counts_.flushed_pixels += expired_.size();
  emit_sorted(expired_, out);
}

}  // namespace threefold
