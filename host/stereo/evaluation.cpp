#include "stereo/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "io/stereo_source.hpp"

namespace threefold {
namespace {

struct PixelTime {
  int64_t t_us;
  uint32_t xy;
  bool operator==(const PixelTime&) const = default;
};
struct PixelTimeHash {
  size_t operator()(const PixelTime& k) const {
    return std::hash<uint64_t>{}(static_cast<uint64_t>(k.t_us) * 0x9E3779B97F4A7C15ull ^ k.xy);
  }
};

// A span {first, last} grown to hold t; {0, -1} is empty.
void extend(std::array<int64_t, 2>& span, int64_t t) {
  if (span[1] < span[0])
    span = {t, t};
  else
    span = {std::min(span[0], t), std::max(span[1], t)};
}

void count(EvaluationResult& r, std::span<const DisparityEvent> events) {
  r.disparity_events = events.size();
  count_disparities(r.histogram, events);
  for (const DisparityEvent& e : events) extend(r.output_span_us, e.t_us);
}

}  // namespace

std::vector<int> EvaluationResult::largest_peaks(size_t k) const {
  std::vector<int> order(histogram.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return histogram[size_t(a)] > histogram[size_t(b)]; });
  order.resize(std::min(k, order.size()));
  return order;
}

namespace {
double covered(const std::array<int64_t, 2>& span, const std::array<int64_t, 2>& other) {
  const int64_t length = span[1] - span[0];
  if (length <= 0) return 1;
  const int64_t overlap = std::min(span[1], other[1]) - std::max(span[0], other[0]);
  return std::clamp(double(overlap) / double(length), 0.0, 1.0);
}
}  // namespace

void count_disparities(std::vector<uint64_t>& events_per_disparity,
                       std::span<const DisparityEvent> events) {
  for (const DisparityEvent& e : events) {
    if (e.disparity >= events_per_disparity.size())
      events_per_disparity.resize(e.disparity + 1u, 0);
    ++events_per_disparity[e.disparity];
  }
}

double EvaluationResult::truth_span_covered() const {
  return covered(truth_span_us, output_span_us);
}
double EvaluationResult::output_span_covered() const {
  return covered(output_span_us, truth_span_us);
}

EvaluationResult evaluate(std::span<const DisparityEvent> events) {
  EvaluationResult r;
  count(r, events);
  r.without_truth = events.size();
  return r;
}

EvaluationResult evaluate(std::span<const DisparityEvent> events,
                          const std::filesystem::path& ground_truth, const ReadOptions& options) {
  auto source = StereoSource::open_single(ground_truth, options);
  if (!source.has_ground_truth()) {
    throw StreamError(ground_truth, {}, BadRecordKind::wrong_column_count,
                      "no ground-truth column (expected t x y p camera ground_truth)");
  }
  EvaluationResult r;
  count(r, events);
  std::unordered_map<PixelTime, float, PixelTimeHash> truth;
  EventChunk chunk;
  while (source.read(chunk)) {
    for (size_t i = 0; i < chunk.events.size(); ++i) {
      const Event& e = chunk.events[i];
      if (e.camera != Camera::left) continue;
      ++r.left_input_events;
      extend(r.truth_span_us, e.t_us);
      r.left_events_in_output_span +=
          e.t_us >= r.output_span_us[0] && e.t_us <= r.output_span_us[1];
      truth[{e.t_us, uint32_t{e.x} | uint32_t{e.y} << 16}] = chunk.ground_truth[i];
    }
  }
  r.truth_read = source.readers().front()->summary();
  for (const DisparityEvent& e : events) {
    const bool in_truth_span = e.t_us >= r.truth_span_us[0] && e.t_us <= r.truth_span_us[1];
    r.disparity_events_in_truth_span += in_truth_span;
    const auto it = truth.find({e.t_us, uint32_t{e.x} | uint32_t{e.y} << 16});
    if (it == truth.end() || !std::isfinite(it->second)) {
      ++r.without_truth;
      r.without_truth_outside_truth_span += !in_truth_span;
      continue;
    }
    const double error = std::abs(double(e.disparity) - double(it->second));
    ++r.evaluated;
    r.abs_error_sum += error;
    r.within_one += error <= 1.0;
    r.over_one += error > 1.0;
    r.over_two += error > 2.0;
    const auto bin = static_cast<size_t>(std::max(0L, std::lround(it->second)));
    if (bin >= r.truth_histogram.size()) r.truth_histogram.resize(bin + 1, 0);
    ++r.truth_histogram[bin];
  }
  return r;
}

}  // namespace threefold
