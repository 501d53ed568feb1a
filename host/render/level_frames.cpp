#include "render/level_frames.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "render/legend.hpp"
#include "render/level_colours.hpp"

namespace threefold {
namespace {

constexpr int camera_gap_px = 4;  // between the two cameras' frames, at scale 1
constexpr Rgb gap_colour{64, 64, 64};

}  // namespace

size_t level_frame_count(std::span<const PixelEvent> levels, int64_t window_us) {
  if (levels.empty()) return 0;
  return window_count(levels.front().t_us, levels.back().t_us, window_us);
}

void render_level_frames(std::span<const PixelEvent> levels, const LevelFrameOptions& options,
                         const std::function<void(const FrameInfo&, const RgbImage&)>& emit) {
  if (options.window_us <= 0 || options.scale <= 0 || options.width <= 0 || options.height <= 0)
    throw std::invalid_argument(fmt::format("level frame options: window {} us, {}x{}, scale {}",
                                            options.window_us, options.width, options.height,
                                            options.scale));
  if (levels.empty()) return;
  const size_t pixels = size_t(options.width) * size_t(options.height);
  std::array<std::vector<int32_t>, 2> state{std::vector<int32_t>(pixels, 0),
                                            std::vector<int32_t>(pixels, 0)};
  const int frame_width = options.width * options.scale, gap = camera_gap_px * options.scale;
  const int frame_height = options.height * options.scale;
  const int legend_scale = frame_legend_scale(options.scale);
  const int64_t first_window_us = frame_window_start(levels.front().t_us, options.window_us);
  const size_t frames = level_frame_count(levels, options.window_us);
  auto next = levels.begin();
  for (size_t index = 0; index < frames; ++index) {
    FrameInfo info{index, first_window_us + int64_t(index) * options.window_us, 0, 0};
    info.end_us = info.begin_us + options.window_us;
    for (; next != levels.end() && next->t_us < info.end_us; ++next) {
      if (next->x >= options.width || next->y >= options.height)
        throw std::invalid_argument(fmt::format(
            "level event at t = {} us, (x, y) = ({}, {}) is outside the {}x{} sensor: give the "
            "sensor size (--sensor WxH)",
            next->t_us, next->x, next->y, options.width, options.height));
      state[size_t(next->camera)][size_t(next->y) * size_t(options.width) + next->x] = next->value;
      ++info.events;
    }
    RgbImage image(2 * frame_width + gap, frame_height + legend_height(legend_scale));
    image.fill_rect(frame_width, 0, gap, frame_height, gap_colour);
    for (size_t camera = 0; camera < 2; ++camera) {
      const int left = camera == 0 ? 0 : frame_width + gap;
      for (int y = 0; y < options.height; ++y)
        for (int x = 0; x < options.width; ++x) {
          const int32_t level = state[camera][size_t(y) * size_t(options.width) + size_t(x)];
          if (level != 0)
            image.fill_rect(left + x * options.scale, y * options.scale, options.scale,
                            options.scale, level_colour(level, options.max_level));
        }
    }
    draw_level_legend(image, frame_height, options.max_level, legend_scale);
    emit(info, image);
  }
}

}  // namespace threefold
