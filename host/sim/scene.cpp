#include "sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace threefold {
namespace {

// Scene layout (scene units). Depths chosen for disparities 14 -> 29 px (object), ~9.4 (bars)
// and ~3.8 (background) at the default rig (f = 250 px, b = 0.3).
constexpr double start_disparity_px = 14.0;
constexpr double end_disparity_px = 29.0;
constexpr double object_half_size = 0.6;
constexpr double bar_depth = 8.0;
constexpr double background_depth = 20.0;
constexpr double bar_ranges[][2] = {{-2.2, -1.7}, {1.5, 2.0}};
constexpr double pi = 3.14159265358979323846;
// The static scene is plain: a level frame integrates brightness change since the start, so a
// textured static scene would leave a copy of itself (at its own disparity) in both level frames.
constexpr float bar_brightness = 0.25f;
constexpr float background_brightness = 0.5f;

}  // namespace

Texture::Texture(uint64_t seed, int size, int cells) : size_(size), texels_(size_t(size) * size) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  // Two octaves of value noise on a periodic lattice: blobs of several pixels, no repetition
  // along an epipolar line within the disparity range.
  std::vector<float> total(texels_.size(), 0.0f);
  float amplitude = 1.0f, weight = 0.0f;
  for (int octave = 0, lattice = cells; octave < 2; ++octave, lattice *= 2, amplitude *= 0.5f) {
    std::vector<float> grid(size_t(lattice) * lattice);
    for (float& g : grid) g = uniform(rng);
    const double scale = double(lattice) / size;
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        const double gx = x * scale, gy = y * scale;
        const int ix = int(gx), iy = int(gy);
        const double fx = gx - ix, fy = gy - iy;
        const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
        auto at = [&](int i, int j) {
          return grid[size_t((j % lattice) * lattice + (i % lattice))];
        };
        const double top = at(ix, iy) * (1 - sx) + at(ix + 1, iy) * sx;
        const double bottom = at(ix, iy + 1) * (1 - sx) + at(ix + 1, iy + 1) * sx;
        total[size_t(y) * size + x] += amplitude * float(top * (1 - sy) + bottom * sy);
      }
    }
    weight += amplitude;
  }
  for (size_t i = 0; i < texels_.size(); ++i) {
    // Stretch to a wide brightness range: 0.05 .. 1.0.
    const float v = std::clamp((total[i] / weight - 0.5f) * 2.2f + 0.5f, 0.0f, 1.0f);
    texels_[i] = 0.05f + 0.95f * v;
  }
}

float Texture::sample(double u, double v) const {
  const double fu = u * size_, fv = v * size_;
  const double flu = std::floor(fu), flv = std::floor(fv);
  const int iu = int(flu), iv = int(flv);
  const float au = float(fu - flu), av = float(fv - flv);
  auto at = [&](int i, int j) {
    i %= size_;
    j %= size_;
    if (i < 0) i += size_;
    if (j < 0) j += size_;
    return texels_[size_t(j) * size_ + i];
  };
  const float top = at(iu, iv) * (1 - au) + at(iu + 1, iv) * au;
  const float bottom = at(iu, iv + 1) * (1 - au) + at(iu + 1, iv + 1) * au;
  return top * (1 - av) + bottom * av;
}

Scene::Scene(const SimConfig& config)
    : config_(config),
      cx_(config.width / 2.0),
      cy_(config.height / 2.0),
      object_texture_(config.seed, 256, 12) {}

ObjectPose Scene::object_at(double t_s) const {
  const double fb = config_.focal_px * config_.baseline;
  const double z0 = fb / start_disparity_px, z1 = fb / end_disparity_px;
  const double phase = std::clamp(t_s / config_.duration_s, 0.0, 1.0);
  // Towards the rig while swaying sideways and jumping twice.
  return ObjectPose{0.25 * std::sin(2 * pi * phase), 0.1 - 0.4 * std::abs(std::sin(2 * pi * phase)),
                    z0 + (z1 - z0) * phase, object_half_size};
}

PixelBox Scene::footprint(Camera camera, const ObjectPose& pose, int margin) const {
  const double f = config_.focal_px;
  const double u0 = f * (pose.x - pose.half_size - camera_x(camera)) / pose.z + cx_;
  const double u1 = f * (pose.x + pose.half_size - camera_x(camera)) / pose.z + cx_;
  const double v0 = f * (pose.y - pose.half_size) / pose.z + cy_;
  const double v1 = f * (pose.y + pose.half_size) / pose.z + cy_;
  return PixelBox{std::max(0, int(std::floor(u0)) - margin),
                  std::max(0, int(std::floor(v0)) - margin),
                  std::min(config_.width, int(std::ceil(u1)) + margin),
                  std::min(config_.height, int(std::ceil(v1)) + margin)};
}

void Scene::render_static(Camera camera, std::vector<float>& brightness,
                          std::vector<float>& depth) const {
  brightness.assign(size_t(config_.width) * config_.height, 0.0f);
  depth.assign(brightness.size(), 0.0f);
  const double f = config_.focal_px;
  for (int y = 0; y < config_.height; ++y) {
    for (int x = 0; x < config_.width; ++x) {
      const double rx = (x + 0.5 - cx_) / f;
      const size_t i = size_t(y) * config_.width + x;
      const double bx = camera_x(camera) + rx * bar_depth;
      bool on_bar = false;
      for (const auto& range : bar_ranges) on_bar |= bx >= range[0] && bx < range[1];
      if (on_bar) {
        brightness[i] = bar_brightness;
        depth[i] = float(bar_depth);
      } else {
        brightness[i] = background_brightness;
        depth[i] = float(background_depth);
      }
    }
  }
}

bool Scene::object_hit(Camera camera, const ObjectPose& pose, int x, int y, float& brightness,
                       float& depth) const {
  const double f = config_.focal_px;
  const double wx = camera_x(camera) + (x + 0.5 - cx_) / f * pose.z;
  const double wy = (y + 0.5 - cy_) / f * pose.z;
  const double u = (wx - pose.x) / (2 * pose.half_size), v = (wy - pose.y) / (2 * pose.half_size);
  if (u < -0.5 || u >= 0.5 || v < -0.5 || v >= 0.5) return false;
  brightness = object_texture_.sample(u + 0.5, v + 0.5);
  depth = float(pose.z);
  return true;
}

}  // namespace threefold
