// The throughput timeline stays within its bins however long the run, and loses no event.
#include <gtest/gtest.h>

#include <numeric>

#include "model_cycle/throughput_timeline.hpp"

namespace threefold::model {
namespace {

uint64_t total_inputs(const std::vector<TimelineBin>& bins) {
  return std::accumulate(bins.begin(), bins.end(), uint64_t{0},
                         [](uint64_t sum, const TimelineBin& b) { return sum + b.input_events; });
}

TEST(ThroughputTimeline, ShortRunsKeepTheRequestedBins) {
  ThroughputTimeline timeline(1000, 8);
  timeline.add_input(0, 3);
  timeline.add_input(2500, 4);
  timeline.add_disparity(2999);
  const auto bins = timeline.bins();
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(timeline.bin_us(), 1000);
  EXPECT_EQ(bins[0].input_events, 3u);
  EXPECT_EQ(bins[1].input_events, 0u);  // empty bins are kept
  EXPECT_EQ(bins[2].input_events, 4u);
  EXPECT_EQ(bins[2].disparity_events, 1u);
  EXPECT_EQ(bins[2].start_us, 2000);
}

TEST(ThroughputTimeline, LongRunsWidenTheBinsAndKeepEveryEvent) {
  ThroughputTimeline timeline(1000, 8);
  for (int ms = 0; ms < 100; ++ms) {
    timeline.add_input(ms * 1000.0 + 10, 2);
    timeline.add_disparity(ms * 1000.0 + 20);
  }
  const auto bins = timeline.bins();
  EXPECT_LE(bins.size(), 8u);
  EXPECT_EQ(timeline.bin_us(), 16000);  // 100 ms needs 7 bins of 16 ms
  EXPECT_EQ(timeline.requested_bin_us(), 1000);
  EXPECT_EQ(total_inputs(bins), 200u);
  EXPECT_EQ(bins[0].input_events, 32u);  // ms 0..15
  EXPECT_EQ(bins[0].disparity_events, 16u);
  EXPECT_EQ(bins[6].start_us, 96000);
  EXPECT_EQ(bins[6].input_events, 8u);  // ms 96..99
}

}  // namespace
}  // namespace threefold::model
