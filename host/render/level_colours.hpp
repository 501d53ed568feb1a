#pragma once
// The colour map of rendered level frames (DESIGN 2.3: a pixel's level is the sum of its
// aggregated polarities): 0 black; positive levels orange, brighter up to white-hot yellow at
// +max_level; negative levels blue, brighter up to cyan at -max_level. Beyond ±max_level the
// end colours. Drawn as the legend under every level frame.
#include "render/rgb_image.hpp"

namespace threefold {

Rgb level_colour(int level, int max_level);

}  // namespace threefold
