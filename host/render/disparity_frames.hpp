#pragma once
// Disparity events accumulated over fixed time windows into images: each pixel shows the newest
// disparity event of the window at its position (black: none), with the legend underneath.
#include <cstdint>
#include <functional>
#include <span>

#include "render/rgb_image.hpp"
#include "stereo/stereo_params.hpp"

namespace threefold {

struct FrameOptions {
  int64_t window_us = 10'000;
  int width = 0, height = 0;  // the sensor's
  int max_disparity = 31;     // the colour map's top
  int scale = 1;              // each sensor pixel drawn as scale x scale
};

struct FrameInfo {
  size_t index = 0;
  int64_t begin_us = 0, end_us = 0;  // [begin, end)
  uint64_t events = 0;
};

// Windows start at a multiple of window_us: the first holds the first event, the last the
// newest; empty windows between are frames too, so that frame N always begins N windows in.
size_t frame_count(std::span<const DisparityEvent> events, int64_t window_us);
// The start of the window holding t_us (floor, for times before 0 too), and how many windows
// span first_us .. last_us.
int64_t frame_window_start(int64_t t_us, int64_t window_us);
size_t window_count(int64_t first_us, int64_t last_us, int64_t window_us);
// The legend's digits stay legible on frames drawn at one pixel per sensor pixel.
int frame_legend_scale(int pixel_scale);

// Calls `emit` once per frame, in time order. Events may come in any order; one outside the
// sensor is an std::invalid_argument naming it.
void render_disparity_frames(std::span<const DisparityEvent> events, const FrameOptions& options,
                             const std::function<void(const FrameInfo&, const RgbImage&)>& emit);

}  // namespace threefold
