#pragma once
// Every stage of the software reference accounts for its events: what came in went out, was
// merged into an event that went out, or is still held. Printed by `threefold run`, checked by
// the tests and the huge-stream benchmark.
#include <array>
#include <cstdint>

#include "stereo/polarity_aggregator.hpp"

namespace threefold {

struct StageAccounting {
  std::array<AggregationCounts, 2> aggregation;  // left, right
  uint64_t level_events = 0;                     // in = out: one level event per aggregated event
  uint64_t disparity_in_events = 0;              // level events of both cameras
  uint64_t disparity_out_events = 0;             // one per left level event
  uint64_t right_frame_updates = 0;              // right level events update the right frame only

  uint64_t aggregated_events() const;
  bool balanced() const;
};

}  // namespace threefold
