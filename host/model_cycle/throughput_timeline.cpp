#include "model_cycle/throughput_timeline.hpp"

#include <stdexcept>

namespace threefold::model {

ThroughputTimeline::ThroughputTimeline(double bin_us, size_t max_bins)
    : requested_bin_us_(bin_us), bin_us_(bin_us), max_bins_(max_bins) {
  if (!(bin_us > 0) || max_bins < 2)
    throw std::invalid_argument("throughput timeline: bin width must be positive, 2 bins or more");
}

std::pair<uint64_t, uint64_t>& ThroughputTimeline::counts(double t_us) {
  auto bin = size_t(t_us / bin_us_);
  while (bin >= max_bins_) {
    widen();
    bin = size_t(t_us / bin_us_);
  }
  if (bin >= counts_.size()) counts_.resize(bin + 1, {0, 0});
  return counts_[bin];
}

void ThroughputTimeline::widen() {
  for (size_t i = 0; i < counts_.size(); i += 2) {
    auto merged = counts_[i];
    if (i + 1 < counts_.size()) {
      merged.first += counts_[i + 1].first;
      merged.second += counts_[i + 1].second;
    }
    counts_[i / 2] = merged;
  }
  counts_.resize((counts_.size() + 1) / 2);
  bin_us_ *= 2;
}

std::vector<TimelineBin> ThroughputTimeline::bins() const {
  std::vector<TimelineBin> out;
  out.reserve(counts_.size());
  for (size_t i = 0; i < counts_.size(); ++i)
    out.push_back({double(i) * bin_us_, counts_[i].first, counts_[i].second});
  return out;
}

}  // namespace threefold::model
