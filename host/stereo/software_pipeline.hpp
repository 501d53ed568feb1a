#pragma once
// The software reference (DESIGN 1, "Software" row of the paper's Table 1): aggregation, level
// production and disparity for both cameras in the canonical order, event by event.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "stereo/disparity_matcher.hpp"
#include "stereo/level_producer.hpp"
#include "stereo/polarity_aggregator.hpp"
#include "stereo/stage_accounting.hpp"

namespace threefold {

struct StageCounts {
  uint64_t input_events = 0;
  std::array<uint64_t, 2> input_per_camera{};
  uint64_t aggregated_events = 0;  // = level events
  uint64_t disparity_events = 0;
};

// Level production and disparity: the host stages every design shares.
class HostStages {
 public:
  explicit HostStages(const StereoParams& params)
      : levels_(params.width, params.height), matcher_(params) {}

  void push(const PixelEvent& aggregated, std::vector<DisparityEvent>& out) {
    push_level(levels_.push(aggregated), out);
  }
  // For designs whose device produced the levels itself.
  void push_level(const PixelEvent& level, std::vector<DisparityEvent>& out) {
    DisparityEvent d;
    if (matcher_.push(level, d)) out.push_back(d);
  }

 private:
  LevelProducer levels_;
  DisparityMatcher matcher_;
};

class SoftwarePipeline {
 public:
  explicit SoftwarePipeline(const StereoParams& params);

  // Events in the canonical merged order; appends the disparity events they produce.
  void push(std::span<const Event> events, std::vector<DisparityEvent>& out);
  // The end-of-stream flush (left camera first).
  void finish(std::vector<DisparityEvent>& out);
  const StageCounts& counts() const { return counts_; }
  StageAccounting accounting() const;
  // When set, every aggregated event is also appended here (for comparisons with designs).
  void record_aggregated(std::vector<PixelEvent>* log) { aggregated_log_ = log; }

 private:
  void forward(std::vector<DisparityEvent>& out);

  std::array<PolarityAggregator, 2> aggregators_;
  HostStages host_;
  std::vector<PixelEvent> aggregated_;
  StageCounts counts_;
  uint64_t right_level_events_ = 0;
  std::vector<PixelEvent>* aggregated_log_ = nullptr;
};

}  // namespace threefold
