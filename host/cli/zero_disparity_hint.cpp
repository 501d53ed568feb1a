#include "cli/zero_disparity_hint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "cli/cli_support.hpp"

namespace threefold::cli {

bool warn_if_zero_disparity_dominates(std::span<const uint64_t> events_per_disparity) {
  // Fewer events than this and a histogram's largest bin is chance.
  constexpr uint64_t enough_events = 100;
  if (events_per_disparity.size() < 2) return false;
  const uint64_t total =
      std::accumulate(events_per_disparity.begin(), events_per_disparity.end(), uint64_t{0});
  const uint64_t at_zero = events_per_disparity[0];
  const uint64_t next_largest =
      *std::max_element(events_per_disparity.begin() + 1, events_per_disparity.end());
  if (total < enough_events || at_zero <= 2 * next_largest) return false;
  fmt::print(stderr,
             "warning: d = 0 is by far the most frequent disparity ({} of {} events, {:.1f}%; "
             "the next most frequent has {}). A window with no right-camera events makes every "
             "candidate tie, and ties give d = 0, so these events are mostly not depth: expected "
             "on a sparse recording; otherwise check that LEFT and RIGHT are not swapped (the "
             "left camera's file first, or --left-camera) and --deadline-us\n",
             with_commas(at_zero), with_commas(total), 100.0 * double(at_zero) / double(total),
             with_commas(next_largest));
  return true;
}

}  // namespace threefold::cli
