#include "stereo/software_pipeline.hpp"

namespace threefold {

SoftwarePipeline::SoftwarePipeline(const StereoParams& params)
    : aggregators_{PolarityAggregator(params.width, params.height, params.deadline_us,
                                      Camera::left),
                   PolarityAggregator(params.width, params.height, params.deadline_us,
                                      Camera::right)},
      host_(params) {}

void SoftwarePipeline::forward(std::vector<DisparityEvent>& out) {
  const size_t before = out.size();
  if (aggregated_log_)
    aggregated_log_->insert(aggregated_log_->end(), aggregated_.begin(), aggregated_.end());
  for (const PixelEvent& a : aggregated_) {
    host_.push(a, out);
    right_level_events_ += a.camera == Camera::right;
  }
  counts_.aggregated_events += aggregated_.size();
  counts_.disparity_events += out.size() - before;
  aggregated_.clear();
}

void SoftwarePipeline::push(std::span<const Event> events, std::vector<DisparityEvent>& out) {
  for (const Event& e : events) {
    aggregators_[static_cast<size_t>(e.camera)].push(e, aggregated_);
    ++counts_.input_per_camera[static_cast<size_t>(e.camera)];
    if (!aggregated_.empty()) forward(out);
  }
  counts_.input_events += events.size();
}

StageAccounting SoftwarePipeline::accounting() const {
  StageAccounting a;
  a.aggregation = {aggregators_[0].counts(), aggregators_[1].counts()};
  a.level_events = counts_.aggregated_events;
  a.disparity_in_events = counts_.aggregated_events;
  a.disparity_out_events = counts_.disparity_events;
  a.right_frame_updates = right_level_events_;
  return a;
}

void SoftwarePipeline::finish(std::vector<DisparityEvent>& out) {
  aggregators_[0].flush(aggregated_);
  aggregators_[1].flush(aggregated_);
  forward(out);
}

}  // namespace threefold
