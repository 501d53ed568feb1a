// Disparity frames: windows, pixels, the colour map and the PNG files they are written as.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "render/disparity_colours.hpp"
#include "render/disparity_frames.hpp"
#include "render/legend.hpp"
#include "render/level_colours.hpp"
#include "render/level_frames.hpp"
#include "render/rgb_image.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

DisparityEvent at(int64_t t_us, uint16_t x, uint16_t y, uint16_t d) { return {t_us, x, y, d, 0}; }

struct Frame {
  FrameInfo info;
  RgbImage image;
};

std::vector<Frame> render(const std::vector<DisparityEvent>& events, const FrameOptions& options) {
  std::vector<Frame> frames;
  render_disparity_frames(events, options, [&](const FrameInfo& info, const RgbImage& image) {
    frames.push_back({info, image});
  });
  return frames;
}

FrameOptions small_sensor(int scale = 1) {
  FrameOptions options;
  options.window_us = 10;
  options.width = 4;
  options.height = 3;
  options.max_disparity = 8;
  options.scale = scale;
  return options;
}

TEST(DisparityColours, EndsAndMiddleAreTheRampsStopsAndNoneIsBlack) {
  EXPECT_EQ(disparity_colour(0, 8), (Rgb{20, 30, 160}));
  EXPECT_EQ(disparity_colour(4, 8), (Rgb{40, 190, 60}));
  EXPECT_EQ(disparity_colour(8, 8), (Rgb{220, 20, 20}));
  EXPECT_EQ(disparity_colour(9, 8), disparity_colour(8, 8));
  for (int d = 0; d <= 31; ++d) {
    EXPECT_NE(disparity_colour(d, 31), no_event_colour) << d;
    if (d > 0) {
      EXPECT_NE(disparity_colour(d, 31), disparity_colour(d - 1, 31)) << d;
    }
  }
}

TEST(DisparityFrames, WindowsStartAtMultiplesAndEmptyOnesAreFramesToo) {
  const std::vector<DisparityEvent> events{at(15, 0, 0, 1), at(17, 1, 0, 2), at(42, 2, 1, 3)};
  EXPECT_EQ(frame_count(events, 10), 4u);  // [10,20) [20,30) [30,40) [40,50)
  const auto frames = render(events, small_sensor());
  ASSERT_EQ(frames.size(), 4u);
  const std::vector<uint64_t> counts{2, 0, 0, 1};
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].info.index, i);
    EXPECT_EQ(frames[i].info.begin_us, 10 + 10 * int64_t(i));
    EXPECT_EQ(frames[i].info.end_us, frames[i].info.begin_us + 10);
    EXPECT_EQ(frames[i].info.events, counts[i]) << i;
  }
  EXPECT_EQ(frames[0].image.at(0, 0), disparity_colour(1, 8));
  EXPECT_EQ(frames[0].image.at(1, 0), disparity_colour(2, 8));
  EXPECT_EQ(frames[0].image.at(2, 1), no_event_colour);
  EXPECT_EQ(frames[3].image.at(2, 1), disparity_colour(3, 8));
  EXPECT_EQ(frames[1].image.at(0, 0), no_event_colour);
}

TEST(DisparityFrames, TheNewestEventOfTheWindowWinsInAnyInputOrder) {
  const std::vector<DisparityEvent> in_order{at(1, 3, 2, 5), at(4, 3, 2, 7)};
  const std::vector<DisparityEvent> reversed{in_order[1], in_order[0]};
  for (const auto& events : {in_order, reversed}) {
    const auto frames = render(events, small_sensor());
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].image.at(3, 2), disparity_colour(7, 8));
  }
}

TEST(DisparityFrames, ScaleDrawsBlocksAndTheLegendSitsBelowTheSensor) {
  const auto frames = render({at(0, 1, 1, 8)}, small_sensor(3));
  ASSERT_EQ(frames.size(), 1u);
  const RgbImage& image = frames[0].image;
  EXPECT_EQ(image.width(), 12);
  EXPECT_EQ(image.height(), 9 + legend_height(3));
  for (int y = 3; y < 6; ++y)
    for (int x = 3; x < 6; ++x) EXPECT_EQ(image.at(x, y), disparity_colour(8, 8));
  EXPECT_EQ(image.at(2, 3), no_event_colour);
  // The colour bar: d = 0 at the left edge, the largest disparity at the right.
  const int bar_row = 9 + legend_height(3) / 4;
  EXPECT_EQ(image.at(0, bar_row), disparity_colour(0, 8));
  EXPECT_EQ(image.at(11, bar_row), disparity_colour(8, 8));
}

TEST(DisparityFrames, AnEventOutsideTheSensorIsAnError) {
  EXPECT_THROW(render({at(0, 4, 0, 1)}, small_sensor()), std::invalid_argument);
  EXPECT_THROW(render({at(0, 0, 3, 1)}, small_sensor()), std::invalid_argument);
}

TEST(DisparityFrames, TimesBeforeZeroFallInTheWindowBelowThem) {
  const auto frames = render({at(-5, 0, 0, 1), at(5, 0, 0, 2)}, small_sensor());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].info.begin_us, -10);
  EXPECT_EQ(frames[1].info.begin_us, 0);
}

PixelEvent level_at(int64_t t_us, uint16_t x, uint16_t y, int32_t level, Camera camera) {
  return {t_us, x, y, level, camera};
}

std::vector<Frame> render_levels(const std::vector<PixelEvent>& levels,
                                 const LevelFrameOptions& options) {
  std::vector<Frame> frames;
  render_level_frames(levels, options, [&](const FrameInfo& info, const RgbImage& image) {
    frames.push_back({info, image});
  });
  return frames;
}

TEST(LevelColours, ZeroIsBlackSignsAreBlueAndOrangeAndTheEndsClamp) {
  EXPECT_EQ(level_colour(0, 4), (Rgb{0, 0, 0}));
  EXPECT_EQ(level_colour(4, 4), (Rgb{255, 240, 160}));
  EXPECT_EQ(level_colour(-4, 4), (Rgb{160, 240, 255}));
  EXPECT_EQ(level_colour(40, 4), level_colour(4, 4));
  EXPECT_GT(level_colour(1, 4).r, level_colour(1, 4).b);    // positive: warm
  EXPECT_GT(level_colour(-1, 4).b, level_colour(-1, 4).r);  // negative: cold
  EXPECT_GT(level_colour(2, 4).g, level_colour(1, 4).g);    // brighter as |level| grows
}

// Levels are state: a pixel keeps its level in later windows until a level event changes it;
// the right camera is drawn right of the left one, past a 4-pixel gap.
TEST(LevelFrames, EachFrameShowsTheLevelsAtItsWindowsEndForBothCameras) {
  LevelFrameOptions options;
  options.window_us = 100;
  options.width = 4;
  options.height = 2;
  options.max_level = 2;
  const std::vector<PixelEvent> levels{level_at(10, 1, 0, 2, Camera::left),
                                       level_at(20, 3, 1, -1, Camera::right),
                                       level_at(250, 1, 0, 0, Camera::left)};
  const auto frames = render_levels(levels, options);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].info.events, 2u);
  EXPECT_EQ(frames[1].info.events, 0u);
  EXPECT_EQ(frames[2].info.events, 1u);
  EXPECT_EQ(frames[0].image.width(), 2 * 4 + 4);
  for (size_t i : {size_t(0), size_t(1)}) {
    EXPECT_EQ(frames[i].image.at(1, 0), level_colour(2, 2)) << i;
    EXPECT_EQ(frames[i].image.at(4 + 4 + 3, 1), level_colour(-1, 2)) << i;
  }
  EXPECT_EQ(frames[2].image.at(1, 0), (Rgb{0, 0, 0}));  // back to level 0
  EXPECT_EQ(frames[2].image.at(4 + 4 + 3, 1), level_colour(-1, 2));
}

TEST(LevelFrames, AnEventOutsideTheSensorIsAnError) {
  LevelFrameOptions options;
  options.width = 4;
  options.height = 2;
  options.max_level = 1;
  EXPECT_THROW(render_levels({level_at(0, 4, 0, 1, Camera::left)}, options), std::invalid_argument);
}

TEST(RgbImagePng, WrittenFramesReadBackPixelForPixel) {
  const auto frames = render({at(0, 1, 2, 3), at(3, 3, 0, 8)}, small_sensor(2));
  const auto path = test::temp_dir() / "frame.png";
  write_png(path, frames[0].image);
  const RgbImage back = read_png(path);
  ASSERT_EQ(back.width(), frames[0].image.width());
  ASSERT_EQ(back.height(), frames[0].image.height());
  EXPECT_EQ(back.pixels(), frames[0].image.pixels());
}

TEST(RgbImagePng, AnUnwritablePathIsAnErrorNamingIt) {
  const RgbImage image(2, 2);
  try {
    write_png(test::temp_dir() / "missing_folder" / "frame.png", image);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing_folder/frame.png"), std::string::npos)
        << e.what();
  }
}

TEST(RgbImagePng, AFileThatIsNotAPngIsAnErrorNotACrash) {
  const auto path = test::write_file("not.png", std::string("this is not a PNG file"));
  EXPECT_THROW(read_png(path), std::runtime_error);
}

}  // namespace
}  // namespace threefold
