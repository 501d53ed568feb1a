#include "render/legend.hpp"

#include <array>
#include <cmath>
#include <string>

#include "render/disparity_colours.hpp"
#include "render/level_colours.hpp"

namespace threefold {
namespace {

constexpr int glyph_width = 3, glyph_height = 5, gap = 2, bar_height = 5;
constexpr Rgb text_colour{230, 230, 230};

// 3x5 glyphs, one row per 3-bit value (bit 2 is the left column): digits and 'd', '=', '-'.
constexpr std::array<std::array<uint8_t, glyph_height>, 13> glyphs{{
    {7, 5, 5, 5, 7},  // 0
    {2, 6, 2, 2, 7},  // 1
    {7, 1, 7, 4, 7},  // 2
    {7, 1, 7, 1, 7},  // 3
    {5, 5, 7, 1, 1},  // 4
    {7, 4, 7, 1, 7},  // 5
    {7, 4, 7, 5, 7},  // 6
    {7, 1, 1, 1, 1},  // 7
    {7, 5, 7, 5, 7},  // 8
    {7, 5, 7, 1, 7},  // 9
    {1, 1, 7, 5, 7},  // d
    {0, 7, 0, 7, 0},  // =
    {0, 0, 7, 0, 0},  // -
}};

int glyph_index(char c) { return c == 'd' ? 10 : c == '=' ? 11 : c == '-' ? 12 : c - '0'; }

int text_width(const std::string& text, int scale) {
  return text.empty() ? 0 : int(text.size()) * (glyph_width + 1) * scale - scale;
}

void draw_text(RgbImage& image, int left, int top, const std::string& text, int scale) {
  for (size_t i = 0; i < text.size(); ++i) {
    const auto& glyph = glyphs[size_t(glyph_index(text[i]))];
    const int x0 = left + int(i) * (glyph_width + 1) * scale;
    for (int row = 0; row < glyph_height; ++row)
      for (int column = 0; column < glyph_width; ++column)
        if (glyph[size_t(row)] >> (glyph_width - 1 - column) & 1)
          image.fill_rect(x0 + column * scale, top + row * scale, scale, scale, text_colour);
  }
}

}  // namespace

int legend_height(int scale) { return (gap + bar_height + gap + glyph_height + gap) * scale; }

void draw_legend(RgbImage& image, int top, int max_disparity, int scale) {
  const int bar_top = top + gap * scale;
  for (int x = 0; x < image.width(); ++x) {
    const int d =
        image.width() > 1 ? (x * max_disparity + (image.width() - 1) / 2) / (image.width() - 1) : 0;
    image.fill_rect(x, bar_top, 1, bar_height * scale, disparity_colour(d, max_disparity));
  }
  const int text_top = bar_top + (bar_height + gap) * scale;
  const std::string low = "d=0", middle = std::to_string(max_disparity / 2),
                    high = std::to_string(max_disparity);
  draw_text(image, 0, text_top, low, scale);
  draw_text(image, (image.width() - text_width(middle, scale)) / 2, text_top, middle, scale);
  draw_text(image, image.width() - text_width(high, scale), text_top, high, scale);
}

void draw_level_legend(RgbImage& image, int top, int max_level, int scale) {
  const int bar_top = top + gap * scale;
  for (int x = 0; x < image.width(); ++x) {
    const int level = image.width() > 1
                          ? int(std::lround(-max_level + 2.0 * max_level * x / (image.width() - 1)))
                          : 0;
    image.fill_rect(x, bar_top, 1, bar_height * scale, level_colour(level, max_level));
  }
  const int text_top = bar_top + (bar_height + gap) * scale;
  const std::string high = std::to_string(max_level);
  std::string low = high;
  low.insert(low.begin(), '-');  // not "-" + high: g++ 12 warns falsely (-Wrestrict) on that
  draw_text(image, 0, text_top, low, scale);
  draw_text(image, (image.width() - text_width("0", scale)) / 2, text_top, "0", scale);
  draw_text(image, image.width() - text_width(high, scale), text_top, high, scale);
}

}  // namespace threefold
