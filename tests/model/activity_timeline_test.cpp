// The activity timeline: spans split at bin edges, every cycle kept when the bins widen.
#include "cycle/activity_timeline.hpp"

#include <gtest/gtest.h>

namespace threefold::model {
namespace {

TEST(ActivityTimeline, ASpanIsSplitAtBinEdges) {
  ActivityTimeline timeline(10, 64);
  timeline.add(0, ActivityTimeline::busy, 5, 27);
  timeline.add(0, ActivityTimeline::stalled, 27, 30);
  const auto& bins = timeline.bins(0);
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(bins[0], (std::array<uint64_t, 2>{5, 0}));
  EXPECT_EQ(bins[1], (std::array<uint64_t, 2>{10, 0}));
  EXPECT_EQ(bins[2], (std::array<uint64_t, 2>{7, 3}));
  EXPECT_TRUE(timeline.bins(1).empty());  // a kernel never active
}

TEST(ActivityTimeline, LongRunsWidenEveryKernelsBinsAndKeepEveryCycle) {
  ActivityTimeline timeline(10, 4);
  timeline.add(0, ActivityTimeline::busy, 0, 40);      // fills the four bins
  timeline.add(1, ActivityTimeline::stalled, 35, 75);  // needs eight: the bins double
  EXPECT_EQ(timeline.bin_cycles(), 20u);
  ASSERT_EQ(timeline.bins(0).size(), 2u);
  EXPECT_EQ(timeline.bins(0)[0][0] + timeline.bins(0)[1][0], 40u);
  uint64_t stalled = 0;
  for (const auto& bin : timeline.bins(1)) stalled += bin[1];
  EXPECT_EQ(stalled, 40u);
  EXPECT_EQ(timeline.bins(1).size(), 4u);  // up to cycle 75 in bins of 20
}

TEST(ActivityTimeline, AnEmptySpanAddsNothing) {
  ActivityTimeline timeline(10);
  timeline.add(0, ActivityTimeline::busy, 7, 7);
  EXPECT_TRUE(timeline.bins(0).empty());
}

}  // namespace
}  // namespace threefold::model
