#include "stereo/stage_accounting.hpp"

namespace threefold {

uint64_t StageAccounting::aggregated_events() const {
  uint64_t total = 0;
  for (const AggregationCounts& a : aggregation) total += a.expired_pixels + a.flushed_pixels;
  return total;
}

bool StageAccounting::balanced() const {
  return aggregation[0].balanced() && aggregation[1].balanced() &&
         level_events == aggregated_events() && disparity_in_events == level_events &&
         disparity_in_events == disparity_out_events + right_frame_updates;
}

}  // namespace threefold
