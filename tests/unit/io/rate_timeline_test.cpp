#include <gtest/gtest.h>

#include "io/stream_stats.hpp"

namespace threefold {
namespace {

TEST(RateTimeline, BinsEventsPerCameraFromTheFirstBin) {
  RateTimeline timeline(1000);
  const std::vector<Event> events{{2500, 0, 0, 1, Camera::left},
                                  {2999, 0, 0, 1, Camera::right},
                                  {3000, 0, 0, 1, Camera::left},
                                  {6100, 0, 0, 1, Camera::left}};
  timeline.add(events);
  EXPECT_EQ(timeline.first_bin_start_us(), 2000);
  ASSERT_EQ(timeline.counts().size(), 5u);
  EXPECT_EQ(timeline.counts()[0], (std::array<uint64_t, 2>{1, 1}));
  EXPECT_EQ(timeline.counts()[1], (std::array<uint64_t, 2>{1, 0}));
  EXPECT_EQ(timeline.counts()[2], (std::array<uint64_t, 2>{0, 0}));
  EXPECT_EQ(timeline.counts()[4], (std::array<uint64_t, 2>{1, 0}));
}

TEST(CameraStats, PeakIsTheBusiestMillisecond) {
  CameraStats stats;
  for (int64_t t : {0, 10, 1500, 1600, 1700, 1999, 2000}) stats.add({t, 0, 0, 1, Camera::left});
  EXPECT_EQ(stats.peak_window_events, 4u);
  EXPECT_EQ(stats.peak_window_start_us, 1000);
  EXPECT_DOUBLE_EQ(stats.peak_rate_ev_per_s(), 4000.0);
  EXPECT_DOUBLE_EQ(stats.mean_rate_ev_per_s(), 7 * 1e6 / 2000);
}

}  // namespace
}  // namespace threefold
