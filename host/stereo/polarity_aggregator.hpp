#pragma once
// Polarity aggregation of one camera (DESIGN 2.2) with O(1) amortised expiry: occupied pixels sit
// in a list ordered by their newest event, so expiry pops from the front instead of scanning the
// frame. Expired pixels of one step are emitted in row-major order, as the contract demands.
#include <cstdint>
#include <vector>

#include "stereo/stereo_params.hpp"

namespace threefold {

// Where one camera's input events went: each starts a pixel (which leaves as one aggregated
// event, by expiry or the end-of-stream flush, or is still held) or merges into an occupied one.
// in_events = expired_pixels + flushed_pixels + merged_events + held_pixels, always.
struct AggregationCounts {
  uint64_t in_events = 0;
  uint64_t expired_pixels = 0;
  uint64_t flushed_pixels = 0;
  uint64_t merged_events = 0;
  uint64_t held_pixels = 0;
  bool balanced() const {
    return in_events == expired_pixels + flushed_pixels + merged_events + held_pixels;
  }
};

class PolarityAggregator {
 public:
  PolarityAggregator(int width, int height, int64_t deadline_us, Camera camera);

  // Expiry at time t, then accumulation; appends the aggregated events this produced.
  void push(const Event& e, std::vector<PixelEvent>& out);
  // Emits every occupied pixel in row-major order and empties the memory.
  void flush(std::vector<PixelEvent>& out);
  const AggregationCounts& counts() const { return counts_; }

 private:
  void unlink(int32_t pixel);
  void append_to_tail(int32_t pixel);
  void emit_sorted(std::vector<int32_t>& pixels, std::vector<PixelEvent>& out);

  int width_;  // the frame's height is acc_.size() / width_
  int64_t deadline_us_;
  Camera camera_;
  std::vector<int32_t> acc_;
  std::vector<int64_t> last_us_;
  std::vector<int32_t> prev_, next_;  // the recency list; -2 marks an EMPTY pixel
  int32_t head_ = -1, tail_ = -1;
  std::vector<int32_t> expired_;
  AggregationCounts counts_;
};

}  // namespace threefold
