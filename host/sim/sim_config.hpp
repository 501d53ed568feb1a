#pragma once
// Every knob of the stereo scene simulator; the defaults make the bundled scene.
#include <cstdint>

namespace threefold {

struct SimConfig {
  // The rig: two rectified pinhole cameras, the right one `baseline` to the right of the left.
  int width = 320;
  int height = 240;
  double focal_px = 250.0;
  double baseline = 0.3;  // scene units (the seed's rig)
  // Time.
  double duration_s = 1.0;
  double step_us = 50.0;  // 20 kHz; event times are interpolated inside a step
  // Pixel model.
  bool log_intensity = true;
  double contrast_threshold = 0.5;  // in log (or linear) intensity
  double refractory_us = 0.0;
  // What real sensors add.
  double noise_hz_per_pixel = 0.1;
  double jitter_us = 0.0;               // Gaussian sigma
  double readout_limit_ev_per_s = 0.0;  // per camera; 0 = unlimited
  // The seed's DVSSimulator instead: frames at frame_rate_hz, 8-bit grey levels, and a grey-level
  // step of n*grey_threshold becomes n identical events sharing the frame's timestamp.
  bool seed_frames = false;
  double frame_rate_hz = 1000.0;
  int grey_threshold = 2;
  uint64_t seed = 1;
};

}  // namespace threefold
