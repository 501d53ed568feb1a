#include "render/disparity_colours.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace threefold {
namespace {

struct Stop {
  double at;  // 0 = d of 0, 1 = the largest disparity
  Rgb colour;
};
// Our own ramp, chosen for distinct neighbours and for reading far as cold and near as warm;
// none of its stops is black, which stays for "no event".
constexpr std::array<Stop, 5> stops{{{0.00, {20, 30, 160}},
                                     {0.25, {0, 150, 230}},
                                     {0.50, {40, 190, 60}},
                                     {0.75, {250, 210, 0}},
                                     {1.00, {220, 20, 20}}}};

uint8_t mix(uint8_t a, uint8_t b, double f) {
  return static_cast<uint8_t>(std::lround(double(a) + (double(b) - double(a)) * f));
}

}  // namespace

Rgb disparity_colour(int disparity, int max_disparity) {
  const double u =
      max_disparity <= 0 ? 0.0 : std::clamp(double(disparity) / double(max_disparity), 0.0, 1.0);
  for (size_t i = 1; i < stops.size(); ++i) {
    if (u > stops[i].at) continue;
    const double f = (u - stops[i - 1].at) / (stops[i].at - stops[i - 1].at);
    const Rgb a = stops[i - 1].colour, b = stops[i].colour;
    return {mix(a.r, b.r, f), mix(a.g, b.g, f), mix(a.b, b.b, f)};
  }
  return stops.back().colour;
}

}  // namespace threefold
