#pragma once
// The colour map of rendered disparity frames: d = 0 (far) dark blue, through cyan, green and
// yellow, to red at the largest disparity (near); black where no event fell in the window. The
// five stops are listed in disparity_colours.cpp and drawn as the legend under every frame.
#include "render/rgb_image.hpp"

namespace threefold {

inline constexpr Rgb no_event_colour{0, 0, 0};

// `disparity` in 0 .. max_disparity; larger values take the last stop's colour.
Rgb disparity_colour(int disparity, int max_disparity);

}  // namespace threefold
