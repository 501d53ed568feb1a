#pragma once
// Quality metrics of DESIGN 2.5 against per-event ground truth.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "io/read_options.hpp"
#include "io/read_summary.hpp"
#include "stereo/stereo_params.hpp"

namespace threefold {

struct EvaluationResult {
  uint64_t disparity_events = 0;
  uint64_t evaluated = 0;          // disparity events with a ground-truth value
  uint64_t without_truth = 0;      // no left event at (t, x, y), or its truth is NaN (noise)
  uint64_t left_input_events = 0;  // 0 when no ground truth was given
  uint64_t within_one = 0;         // |d - d_gt| <= 1
  uint64_t over_one = 0;           // |d - d_gt| > 1
  uint64_t over_two = 0;           // |d - d_gt| > 2
  double abs_error_sum = 0;
  std::vector<uint64_t> histogram;        // output events per disparity value
  std::vector<uint64_t> truth_histogram;  // evaluated events per rounded true disparity
  // The time spans of the disparity events and of the truth's left events (first, last; 0, -1
  // when empty), and the truth's left events inside the disparity events' span: when the two
  // files cover different spans, density over all left events says little.
  std::array<int64_t, 2> output_span_us{0, -1}, truth_span_us{0, -1};
  uint64_t left_events_in_output_span = 0;
  uint64_t disparity_events_in_truth_span = 0;
  uint64_t without_truth_outside_truth_span = 0;  // of without_truth
  ReadSummary truth_read;                         // what reading the truth file skipped

  double match_rate() const { return evaluated ? double(within_one) / double(evaluated) : 0; }
  double mean_abs_error() const { return evaluated ? abs_error_sum / double(evaluated) : 0; }
  double one_pe() const { return evaluated ? double(over_one) / double(evaluated) : 0; }
  double two_pe() const { return evaluated ? double(over_two) / double(evaluated) : 0; }
  double density() const {
    return left_input_events ? double(disparity_events) / double(left_input_events) : 0;
  }
  // Over the time both files cover.
  double density_in_common_span() const {
    return left_events_in_output_span
               ? double(disparity_events_in_truth_span) / double(left_events_in_output_span)
               : 0;
  }
  // The shares of the truth's span and of the disparity events' span that both cover (1 for an
  // empty span).
  double truth_span_covered() const;
  double output_span_covered() const;
  // The disparity values of the k largest histogram bins, largest first.
  std::vector<int> largest_peaks(size_t k) const;
};

// Adds the events to a histogram of events per disparity value (grown as needed).
void count_disparities(std::vector<uint64_t>& events_per_disparity,
                       std::span<const DisparityEvent> events);

// Histogram only (no ground truth).
EvaluationResult evaluate(std::span<const DisparityEvent> events);
// With ground truth: a stereo text file whose sixth column is the true disparity of each event.
EvaluationResult evaluate(std::span<const DisparityEvent> events,
                          const std::filesystem::path& ground_truth, const ReadOptions& options);

}  // namespace threefold
