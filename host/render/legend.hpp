#pragma once
// The legend under a rendered frame: the colour bar from d = 0 to the largest disparity, with
// the two ends and the middle labelled in a small digit font.
#include "render/rgb_image.hpp"

namespace threefold {

// Height in pixels of the legend drawn at `scale` (1 = the smallest font).
int legend_height(int scale);
// Draws the legend across the image's width in rows top .. top + legend_height(scale).
void draw_legend(RgbImage& image, int top, int max_disparity, int scale);
// The level frames' legend: -max_level .. 0 .. max_level (render/level_colours.hpp).
void draw_level_legend(RgbImage& image, int top, int max_level, int scale);

}  // namespace threefold
