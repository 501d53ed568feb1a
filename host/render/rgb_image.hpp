#pragma once
// An 8-bit RGB raster, and writing it as a PNG file (libpng).
#include <cstdint>
#include <filesystem>
#include <vector>

namespace threefold {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

class RgbImage {
 public:
  RgbImage(int width, int height, Rgb fill = {});
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb at(int x, int y) const { return pixels_[index(x, y)]; }
  void set(int x, int y, Rgb colour) { pixels_[index(x, y)] = colour; }
  // Clipped to the image.
  void fill_rect(int x, int y, int width, int height, Rgb colour);
  const std::vector<Rgb>& pixels() const { return pixels_; }

 private:
  size_t index(int x, int y) const { return size_t(y) * size_t(width_) + size_t(x); }
  int width_, height_;
  std::vector<Rgb> pixels_;
};

// Throws std::runtime_error naming the path and libpng's or the system's reason.
void write_png(const std::filesystem::path& path, const RgbImage& image);
// Reads an 8-bit RGB PNG as write_png writes them (for tests and tools).
RgbImage read_png(const std::filesystem::path& path);

}  // namespace threefold
