#include "cycle/activity_timeline.hpp"

#include <algorithm>
#include <stdexcept>

#include "cycle/merge_bin_pairs.hpp"

namespace threefold::model {

ActivityTimeline::ActivityTimeline(uint64_t bin_cycles, size_t max_bins)
    : bin_cycles_(bin_cycles), max_bins_(max_bins) {
  if (bin_cycles == 0 || max_bins < 2)
    throw std::invalid_argument("activity timeline: bin width must be positive, 2 bins or more");
}

void ActivityTimeline::add(size_t kernel, Kind kind, uint64_t from_cycle, uint64_t to_cycle) {
  if (to_cycle <= from_cycle) return;
  while ((to_cycle - 1) / bin_cycles_ >= max_bins_) widen();
  if (kernel >= kernels_.size()) kernels_.resize(kernel + 1);
  auto& bins = kernels_[kernel];
  const size_t last = size_t((to_cycle - 1) / bin_cycles_);
  if (last >= bins.size()) bins.resize(last + 1, {0, 0});
  for (uint64_t at = from_cycle; at < to_cycle;) {
    const size_t bin = size_t(at / bin_cycles_);
    const uint64_t end = std::min(to_cycle, (uint64_t(bin) + 1) * bin_cycles_);
    bins[bin][kind] += end - at;
    at = end;
  }
}

const std::vector<std::array<uint64_t, 2>>& ActivityTimeline::bins(size_t kernel) const {
  static const std::vector<std::array<uint64_t, 2>> none;
  return kernel < kernels_.size() ? kernels_[kernel] : none;
}

void ActivityTimeline::widen() {
  for (auto& bins : kernels_) merge_bin_pairs(bins);
  bin_cycles_ *= 2;
}

}  // namespace threefold::model
