#include "model_cycle/throughput_timeline.hpp"

#include <stdexcept>

#include "cycle/merge_bin_pairs.hpp"

namespace threefold::model {

ThroughputTimeline::ThroughputTimeline(double bin_us, size_t max_bins)
    : requested_bin_us_(bin_us), bin_us_(bin_us), max_bins_(max_bins) {
  if (!(bin_us > 0) || max_bins < 2)
    throw std::invalid_argument("throughput timeline: bin width must be positive, 2 bins or more");
}

std::array<uint64_t, 2>& ThroughputTimeline::counts(double t_us) {
  auto bin = size_t(t_us / bin_us_);
  while (bin >= max_bins_) {
    widen();
    bin = size_t(t_us / bin_us_);
  }
  if (bin >= counts_.size()) counts_.resize(bin + 1, {0, 0});
  return counts_[bin];
}

void ThroughputTimeline::widen() {
  merge_bin_pairs(counts_);
  bin_us_ *= 2;
}

std::vector<TimelineBin> ThroughputTimeline::bins() const {
  std::vector<TimelineBin> out;
  out.reserve(counts_.size());
  for (size_t i = 0; i < counts_.size(); ++i)
    out.push_back({double(i) * bin_us_, counts_[i][input], counts_[i][disparity]});
  return out;
}

}  // namespace threefold::model
