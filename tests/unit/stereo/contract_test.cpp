// The edges of the algorithm's contract (DESIGN 2.2-2.4), each pinned by a small exact case, and
// the fast implementations checked against literal ones on random streams.
#include <gtest/gtest.h>

#include <random>

#include "stereo/disparity_matcher.hpp"
#include "stereo/polarity_aggregator.hpp"
#include "stereo/software_pipeline.hpp"
#include "support/naive_reference.hpp"

namespace threefold {
namespace {

Event ev(int64_t t, int x, int y, int p = 1, Camera c = Camera::left) {
  return Event{t, uint16_t(x), uint16_t(y), int8_t(p), c};
}

TEST(Aggregation, PixelAtExactlyTheDeadlineDoesNotExpire) {
  PolarityAggregator agg(8, 8, 100, Camera::left);
  std::vector<PixelEvent> out;
  agg.push(ev(1000, 1, 1), out);
  agg.push(ev(1100, 2, 2), out);  // last == t - deadline: stays
  EXPECT_TRUE(out.empty());
  agg.push(ev(1101, 3, 3), out);  // last < t - deadline: expires
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], (PixelEvent{1000, 1, 1, 1, Camera::left}));
}

TEST(Aggregation, ExpiredPixelsComeOutInRowMajorOrder) {
  PolarityAggregator agg(8, 8, 10, Camera::right);
  std::vector<PixelEvent> out;
  // Touched in an order far from row-major; all expire at the same event.
  agg.push(ev(1, 5, 6), out);
  agg.push(ev(2, 7, 0), out);
  agg.push(ev(3, 0, 6), out);
  agg.push(ev(4, 2, 3, -1), out);
  agg.push(ev(4, 2, 3, -1), out);
  agg.push(ev(100, 0, 0), out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0], (PixelEvent{2, 7, 0, 1, Camera::right}));
  EXPECT_EQ(out[1], (PixelEvent{4, 2, 3, -2, Camera::right}));
  EXPECT_EQ(out[2], (PixelEvent{3, 0, 6, 1, Camera::right}));
  EXPECT_EQ(out[3], (PixelEvent{1, 5, 6, 1, Camera::right}));
}

TEST(Aggregation, ZeroSumAggregateIsStillEmitted) {
  PolarityAggregator agg(4, 4, 10, Camera::left);
  std::vector<PixelEvent> out;
  agg.push(ev(1, 1, 1, 1), out);
  agg.push(ev(2, 1, 1, -1), out);
  agg.flush(out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].value, 0);
  EXPECT_EQ(out[0].t_us, 2);
}

TEST(Pipeline, EndOfStreamFlushIsLeftFirstThenRowMajor) {
  StereoParams p{.width = 8, .height = 8, .deadline_us = 1000, .block_radius = 1, .disparities = 4};
  // Flush order is what reaches the disparity stage: record it through the level stage.
  PolarityAggregator left(8, 8, 1000, Camera::left), right(8, 8, 1000, Camera::right);
  std::vector<PixelEvent> out;
  right.push(ev(1, 3, 1, 1, Camera::right), out);
  left.push(ev(2, 6, 4), out);
  left.push(ev(3, 1, 4), out);
  right.push(ev(4, 0, 0, 1, Camera::right), out);
  left.push(ev(5, 2, 0), out);
  left.flush(out);
  right.flush(out);
  ASSERT_EQ(out.size(), 5u);
  const int expected[][3] = {{0, 2, 0}, {0, 1, 4}, {0, 6, 4}, {1, 0, 0}, {1, 3, 1}};
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(int(out[i].camera), expected[i][0]) << i;
    EXPECT_EQ(out[i].x, expected[i][1]) << i;
    EXPECT_EQ(out[i].y, expected[i][2]) << i;
  }
  // And the pipeline flushes the same way: 3 left pixels -> 3 disparity events, none from right.
  SoftwarePipeline pipeline(p);
  std::vector<DisparityEvent> disparities;
  const std::vector<Event> events{ev(1, 3, 1, 1, Camera::right), ev(2, 6, 4), ev(3, 1, 4),
                                  ev(4, 0, 0, 1, Camera::right), ev(5, 2, 0)};
  pipeline.push(events, disparities);
  EXPECT_TRUE(disparities.empty());
  pipeline.finish(disparities);
  ASSERT_EQ(disparities.size(), 3u);
  EXPECT_EQ(disparities[0].x, 2);
  EXPECT_EQ(disparities[1].x, 1);
  EXPECT_EQ(disparities[2].x, 6);
}

TEST(Disparity, WindowPixelsOutsideTheFrameReadAsZero) {
  StereoParams p{.width = 6, .height = 4, .deadline_us = 10, .block_radius = 2, .disparities = 4};
  DisparityMatcher m(p);
  DisparityEvent d;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) m.push({0, uint16_t(x), uint16_t(y), 5, Camera::right}, d);
  ASSERT_TRUE(m.push({1, 0, 0, 7, Camera::left}, d));
  // The window at (0, 0) has 3x3 pixels in frame; LL(0,0) = 7, LL elsewhere 0, LR = 5 in frame.
  // SAD(0) = |7-5| + 8*5 = 42; SAD(1) = 7 + 6*5 = 37; SAD(2) = 7 + 3*5 = 22; SAD(3) = 7 (every
  // right pixel x - 3 of the window is outside and reads 0).
  EXPECT_EQ(d.disparity, 3);
  EXPECT_EQ(d.sad, 7u);
  std::vector<int32_t> left(24, 0), right(24, 5);
  left[0] = 7;
  EXPECT_EQ(d, test::naive_disparity(left, right, p, 1, 0, 0));
}

TEST(Disparity, TiesPickTheSmallestDisparity) {
  StereoParams p{.width = 16, .height = 3, .deadline_us = 10, .block_radius = 0, .disparities = 8};
  DisparityMatcher m(p);
  DisparityEvent d;
  // LL(10,1) = 4; LR = 4 at x = 7 (d = 3) and x = 3 (d = 7): two equal minima of SAD 0.
  m.push({0, 7, 1, 4, Camera::right}, d);
  m.push({0, 3, 1, 4, Camera::right}, d);
  ASSERT_TRUE(m.push({1, 10, 1, 4, Camera::left}, d));
  EXPECT_EQ(d.disparity, 3);
  EXPECT_EQ(d.sad, 0u);
  // All-equal SADs: d = 0.
  DisparityMatcher flat(p);
  ASSERT_TRUE(flat.push({1, 5, 1, 0, Camera::left}, d));
  EXPECT_EQ(d.disparity, 0);
}

TEST(Disparity, RightEventsOnlyUpdateTheRightFrame) {
  StereoParams p{.width = 8, .height = 8, .deadline_us = 10, .block_radius = 1, .disparities = 4};
  DisparityMatcher m(p);
  DisparityEvent d;
  EXPECT_FALSE(m.push({0, 1, 1, 3, Camera::right}, d));
}

TEST(Property, FastAggregatorEqualsTheLiteralOne) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 1 + int(rng() % 12), h = 1 + int(rng() % 9);
    const int64_t deadline = int64_t(rng() % 50);
    PolarityAggregator fast(w, h, deadline, Camera::left);
    test::NaiveAggregator naive(w, h, deadline, Camera::left);
    std::vector<PixelEvent> a, b;
    int64_t t = 0;
    for (int i = 0; i < 400; ++i) {
      t += int64_t(rng() % 7);
      const Event e = ev(t, int(rng() % uint32_t(w)), int(rng() % uint32_t(h)), rng() % 2 ? 1 : -1);
      fast.push(e, a);
      naive.push(e, b);
    }
    fast.flush(a);
    naive.flush(b);
    ASSERT_EQ(a, b) << "trial " << trial;
  }
}

TEST(Property, FastSadEqualsTheLiteralOne) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    StereoParams p{.width = 10 + int(rng() % 30),
                   .height = 5 + int(rng() % 10),
                   .deadline_us = 1,
                   .block_radius = int(rng() % 4),
                   .disparities = 1 + int(rng() % 40)};
    DisparityMatcher m(p);
    std::vector<int32_t> left(size_t(p.width) * p.height, 0), right(left.size(), 0);
    DisparityEvent got;
    for (int i = 0; i < 500; ++i) {
      const int x = int(rng() % uint32_t(p.width)), y = int(rng() % uint32_t(p.height));
      const int32_t v = int32_t(rng() % 11) - 5;
      const Camera c = rng() % 2 ? Camera::left : Camera::right;
      (c == Camera::left ? left : right)[size_t(y) * p.width + x] = v;
      if (m.push({i, uint16_t(x), uint16_t(y), v, c}, got)) {
        ASSERT_EQ(got, test::naive_disparity(left, right, p, i, x, y))
            << "trial " << trial << " i " << i;
      }
    }
  }
}

}  // namespace
}  // namespace threefold
