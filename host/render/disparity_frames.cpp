#include "render/disparity_frames.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "render/disparity_colours.hpp"
#include "render/legend.hpp"

namespace threefold {
namespace {

std::pair<int64_t, int64_t> time_span(std::span<const DisparityEvent> events) {
  const auto [first, last] = std::minmax_element(
      events.begin(), events.end(),
      [](const DisparityEvent& a, const DisparityEvent& b) { return a.t_us < b.t_us; });
  return {first->t_us, last->t_us};
}

}  // namespace

int64_t frame_window_start(int64_t t_us, int64_t window_us) {
  const int64_t q = t_us / window_us;
  return (t_us % window_us < 0 ? q - 1 : q) * window_us;
}

size_t window_count(int64_t first_us, int64_t last_us, int64_t window_us) {
  return size_t((frame_window_start(last_us, window_us) - frame_window_start(first_us, window_us)) /
                window_us) +
         1;
}

int frame_legend_scale(int pixel_scale) { return std::max(2, pixel_scale); }

size_t frame_count(std::span<const DisparityEvent> events, int64_t window_us) {
  if (events.empty()) return 0;
  const auto [first_us, last_us] = time_span(events);
  return window_count(first_us, last_us, window_us);
}

void render_disparity_frames(std::span<const DisparityEvent> events, const FrameOptions& options,
                             const std::function<void(const FrameInfo&, const RgbImage&)>& emit) {
  if (options.window_us <= 0 || options.scale <= 0 || options.width <= 0 || options.height <= 0)
    throw std::invalid_argument(fmt::format("frame options: window {} us, {}x{}, scale {}",
                                            options.window_us, options.width, options.height,
                                            options.scale));
  if (events.empty()) return;
  std::vector<DisparityEvent> in_time_order(events.begin(), events.end());
  std::stable_sort(
      in_time_order.begin(), in_time_order.end(),
      [](const DisparityEvent& a, const DisparityEvent& b) { return a.t_us < b.t_us; });
  const int image_height = options.height * options.scale;
  const int64_t first_window_us = frame_window_start(in_time_order.front().t_us, options.window_us);
  const size_t frames = frame_count(in_time_order, options.window_us);
  auto next = in_time_order.begin();
  for (size_t index = 0; index < frames; ++index) {
    RgbImage image(options.width * options.scale,
                   image_height + legend_height(frame_legend_scale(options.scale)),
                   no_event_colour);
    FrameInfo info{index, first_window_us + int64_t(index) * options.window_us, 0, 0};
    info.end_us = info.begin_us + options.window_us;
    for (; next != in_time_order.end() && next->t_us < info.end_us; ++next) {
      if (next->x >= options.width || next->y >= options.height)
        throw std::invalid_argument(
            fmt::format("disparity event at t = {} us, (x, y) = ({}, {}) is outside the {}x{} "
                        "sensor: give the sensor size (--sensor WxH)",
                        next->t_us, next->x, next->y, options.width, options.height));
      image.fill_rect(next->x * options.scale, next->y * options.scale, options.scale,
                      options.scale, disparity_colour(next->disparity, options.max_disparity));
      ++info.events;
    }
    draw_legend(image, image_height, options.max_disparity, frame_legend_scale(options.scale));
    emit(info, image);
  }
}

}  // namespace threefold
