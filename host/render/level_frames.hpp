#pragma once
// Level frames: the level every pixel of both cameras holds at the end of each time window
// (left camera on the left, right on the right), from the level events of the software
// reference's level producer, with the legend underneath.
#include <cstdint>
#include <functional>
#include <span>

#include "render/disparity_frames.hpp"
#include "render/rgb_image.hpp"
#include "stereo/stereo_params.hpp"

namespace threefold {

struct LevelFrameOptions {
  int64_t window_us = 10'000;
  int width = 0, height = 0;  // the sensor's
  int max_level = 0;          // the colour map's ends, ±max_level
  int scale = 1;
};

// The frames' windows as render_disparity_frames makes them (frame N begins N windows in).
size_t level_frame_count(std::span<const PixelEvent> levels, int64_t window_us);

// `levels`: level events (value = the pixel's new level) in time order. Calls `emit` once per
// frame; an event outside the sensor is an std::invalid_argument naming it.
void render_level_frames(std::span<const PixelEvent> levels, const LevelFrameOptions& options,
                         const std::function<void(const FrameInfo&, const RgbImage&)>& emit);

}  // namespace threefold
