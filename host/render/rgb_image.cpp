#include "render/rgb_image.hpp"

#include <fmt/format.h>
#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

namespace threefold {

RgbImage::RgbImage(int width, int height, Rgb fill)
    : width_(width), height_(height), pixels_(size_t(width) * size_t(height), fill) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument(fmt::format("image size {}x{}", width, height));
}

void RgbImage::fill_rect(int x, int y, int width, int height, Rgb colour) {
  for (int row = std::max(0, y); row < std::min(height_, y + height); ++row)
    for (int column = std::max(0, x); column < std::min(width_, x + width); ++column)
      set(column, row, colour);
}

namespace {

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// libpng's error callback must not return. Throwing from it instead of its longjmp: on x86-64
// its C frames have unwind tables, and everything it allocated goes with its struct, which the
// catch below destroys.
[[noreturn]] void throw_png_error(png_structp, png_const_charp message) {
  throw std::runtime_error(message);
}
void ignore_png_warning(png_structp, png_const_charp) {}

}  // namespace

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  File file(std::fopen(path.c_str(), "wb"));
  if (!file)
    throw std::runtime_error(
        fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, throw_png_error, ignore_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error(fmt::format("{}: libpng could not start", path.string()));
  }
  try {
    png_init_io(png, file.get());
    png_set_IHDR(png, info, png_uint_32(image.width()), png_uint_32(image.height()), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    static_assert(sizeof(Rgb) == 3);
    for (int y = 0; y < image.height(); ++y) {
      const Rgb* row = image.pixels().data() + size_t(y) * size_t(image.width());
      png_write_row(png, reinterpret_cast<png_const_bytep>(row));
    }
    png_write_end(png, nullptr);
  } catch (const std::exception& e) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0 || std::ferror(file.get()))
    throw std::runtime_error(
        fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
}

RgbImage read_png(const std::filesystem::path& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file)
    throw std::runtime_error(
        fmt::format("{}: cannot read: {}", path.string(), std::strerror(errno)));
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, throw_png_error, ignore_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error(fmt::format("{}: libpng could not start", path.string()));
  }
  try {
    png_init_io(png, file.get());
    png_read_info(png, info);
    if (png_get_color_type(png, info) != PNG_COLOR_TYPE_RGB || png_get_bit_depth(png, info) != 8)
      throw std::runtime_error("not an 8-bit RGB PNG");
    RgbImage image(int(png_get_image_width(png, info)), int(png_get_image_height(png, info)));
    std::vector<Rgb> row(size_t(image.width()));
    for (int y = 0; y < image.height(); ++y) {
      png_read_row(png, reinterpret_cast<png_bytep>(row.data()), nullptr);
      for (int x = 0; x < image.width(); ++x) image.set(x, y, row[size_t(x)]);
    }
    png_destroy_read_struct(&png, &info, nullptr);
    return image;
  } catch (const std::exception& e) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

}  // namespace threefold
