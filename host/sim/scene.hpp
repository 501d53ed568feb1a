#pragma once
// The default scene, in the spirit of the seed's: a textured square jumping towards the rig so
// that its disparity sweeps from about 14 to 29 px, in front of two static textured bars and a
// plain background plane. Renders brightness and depth per pixel of either camera.
#include <cstdint>
#include <vector>

#include "io/event.hpp"
#include "sim/sim_config.hpp"

namespace threefold {

// A tileable value-noise texture, sampled bilinearly with wrap-around.
class Texture {
 public:
  Texture(uint64_t seed, int size, int cells);
  float sample(double u, double v) const;

 private:
  int size_;
  std::vector<float> texels_;
};

struct ObjectPose {
  double x, y, z;    // centre, scene units
  double half_size;  // half the side of the square
};

struct PixelBox {
  int x0, y0, x1, y1;  // half-open
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

class Scene {
 public:
  explicit Scene(const SimConfig& config);

  ObjectPose object_at(double t_s) const;
  // The object's footprint in a camera's image at a pose, grown by `margin` px and clipped.
  PixelBox footprint(Camera camera, const ObjectPose& pose, int margin) const;
  // Brightness (linear, in (0, 1]) and depth of the static scene (bars and background).
  void render_static(Camera camera, std::vector<float>& brightness,
                     std::vector<float>& depth) const;
  // If the object covers pixel (x, y), its brightness and depth.
  bool object_hit(Camera camera, const ObjectPose& pose, int x, int y, float& brightness,
                  float& depth) const;
  double disparity_at_depth(double z) const { return config_.focal_px * config_.baseline / z; }

 private:
  double camera_x(Camera camera) const { return camera == Camera::left ? 0.0 : config_.baseline; }

  SimConfig config_;
  double cx_, cy_;
  Texture object_texture_;
};

}  // namespace threefold
