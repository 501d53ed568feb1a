#include "sim/event_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "io/event_writer.hpp"
#include "sim/scene.hpp"

namespace threefold {
namespace {

struct Stamped {
  double t_us;
  Event event;
  float truth;
};

// One camera's pixel model: reference level per pixel, crossing detection, interpolation.
class PixelArray {
 public:
  PixelArray(const SimConfig& config, Camera camera, const std::vector<float>& initial_level)
      : config_(config),
        camera_(camera),
        reference_(initial_level),
        previous_(initial_level),
        last_event_us_(initial_level.size(), -std::numeric_limits<double>::infinity()) {}

  // The pixel's level went from previous to `level` during (t0, t1].
  void update(int x, int y, float level, float truth, double t0_us, double t1_us,
              std::vector<Stamped>& out, SimulatedCamera& stats) {
    const size_t i = size_t(y) * config_.width + x;
    const float before = previous_[i];
    previous_[i] = level;
    const double step = config_.seed_frames ? config_.grey_threshold : config_.contrast_threshold;
    const double delta = double(level) - reference_[i];
    const int crossings = int(std::floor(std::abs(delta) / step));
    if (crossings == 0) return;
    const int sign = delta > 0 ? 1 : -1;
    for (int k = 1; k <= crossings; ++k) {
      double t_us = t1_us;
      if (!config_.seed_frames && level != before) {
        const double crossing = reference_[i] + sign * k * step;
        const double fraction =
            std::clamp((crossing - before) / (double(level) - before), 0.0, 1.0);
        t_us = t0_us + fraction * (t1_us - t0_us);
      }
      if (config_.refractory_us > 0 && t_us - last_event_us_[i] < config_.refractory_us) {
        ++stats.suppressed_by_refractory;
        continue;
      }
      last_event_us_[i] = t_us;
      out.push_back({t_us, Event{0, uint16_t(x), uint16_t(y), int8_t(sign), camera_}, truth});
    }
    reference_[i] = float(reference_[i] + sign * crossings * step);
  }

 private:
  const SimConfig& config_;
  Camera camera_;
  std::vector<float> reference_, previous_;
  std::vector<double> last_event_us_;
};

float to_level(const SimConfig& config, float brightness) {
  if (config.seed_frames) return std::round(255.0f * brightness);  // 8-bit grey levels
  return config.log_intensity ? std::log(brightness) : brightness;
}

void finish_camera(const SimConfig& config, std::vector<Stamped>& stamped, SimulatedCamera& cam,
                   std::mt19937_64& rng) {
  if (config.jitter_us > 0) {
    std::normal_distribution<double> jitter(0.0, config.jitter_us);
    for (Stamped& s : stamped) s.t_us = std::max(0.0, s.t_us + jitter(rng));
  }
  for (Stamped& s : stamped) s.event.t_us = std::llround(s.t_us);
  std::stable_sort(stamped.begin(), stamped.end(),
                   [](const Stamped& a, const Stamped& b) { return a.event.t_us < b.event.t_us; });
  const double limit_per_ms = config.readout_limit_ev_per_s / 1000.0;
  int64_t window = -1;
  double in_window = 0;
  for (const Stamped& s : stamped) {
    if (limit_per_ms > 0) {
      if (s.event.t_us / 1000 != window) {
        window = s.event.t_us / 1000;
        in_window = 0;
      }
      if (++in_window > limit_per_ms) {
        ++cam.dropped_by_readout;
        continue;
      }
    }
    cam.events.push_back(s.event);
    cam.ground_truth.push_back(s.truth);
  }
}

}  // namespace

SimulationResult simulate(const SimConfig& config, const std::function<void(double)>& progress) {
  const Scene scene(config);
  SimulationResult result;
  std::mt19937_64 rng(config.seed);
  const double step_us = config.seed_frames ? 1e6 / config.frame_rate_hz : config.step_us;
  const auto steps = int64_t(std::llround(config.duration_s * 1e6 / step_us));
  const size_t pixels = size_t(config.width) * config.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();

  for (Camera camera : {Camera::left, Camera::right}) {
    SimulatedCamera& cam = result.cameras[size_t(camera)];
    std::vector<float> static_brightness, static_depth;
    scene.render_static(camera, static_brightness, static_depth);
    std::vector<float> level(pixels);
    auto render = [&](const ObjectPose& pose, int x, int y, float& lvl, float& depth) {
      float brightness;
      if (!scene.object_hit(camera, pose, x, y, brightness, depth)) {
        brightness = static_brightness[size_t(y) * config.width + x];
        depth = static_depth[size_t(y) * config.width + x];
      }
      lvl = to_level(config, brightness);
    };
    ObjectPose pose = scene.object_at(0.0);
    for (int y = 0; y < config.height; ++y)
      for (int x = 0; x < config.width; ++x) {
        float depth;
        render(pose, x, y, level[size_t(y) * config.width + x], depth);
      }
    PixelArray array(config, camera, level);
    std::vector<Stamped> stamped;
    std::poisson_distribution<int> noise_count(config.noise_hz_per_pixel * double(pixels) *
                                               step_us / 1e6);
    std::uniform_int_distribution<int> pick_x(0, config.width - 1), pick_y(0, config.height - 1);
    std::uniform_real_distribution<double> pick_fraction(0.0, 1.0);

    for (int64_t k = 1; k <= steps; ++k) {
      const double t0 = double(k - 1) * step_us, t1 = double(k) * step_us;
      const ObjectPose previous_pose = pose;
      pose = scene.object_at(t1 / 1e6);
      const PixelBox a = scene.footprint(camera, previous_pose, 1),
                     b = scene.footprint(camera, pose, 1);
      const PixelBox box{std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1),
                         std::max(a.y1, b.y1)};
      for (int y = box.y0; y < box.y1; ++y) {
        for (int x = box.x0; x < box.x1; ++x) {
          float lvl, depth;
          render(pose, x, y, lvl, depth);
          array.update(x, y, lvl, float(scene.disparity_at_depth(depth)), t0, t1, stamped, cam);
        }
      }
      if (config.noise_hz_per_pixel > 0) {
        const int n = noise_count(rng);
        for (int i = 0; i < n; ++i) {
          const Event e{0, uint16_t(pick_x(rng)), uint16_t(pick_y(rng)),
                        int8_t(pick_fraction(rng) < 0.5 ? 1 : -1), camera};
          const double t_us = config.seed_frames ? t1 : t0 + pick_fraction(rng) * step_us;
          stamped.push_back({t_us, e, nan});
          ++cam.noise_events;
        }
      }
      if (progress && k % 1000 == 0) progress((double(camera) + double(k) / double(steps)) / 2.0);
    }
    finish_camera(config, stamped, cam, rng);
  }
  return result;
}

void write_simulation(const SimulationResult& result, const SimConfig& config,
                      const SimOutputPaths& paths, StreamFormat layout) {
  const WriteOptions dat{.width = config.width, .height = config.height};
  for (Camera camera : {Camera::left, Camera::right}) {
    auto writer = open_writer(camera == Camera::left ? paths.left : paths.right, layout, dat);
    writer->write(result.cameras[size_t(camera)].events);
    writer->finish();
  }
  // Ground truth in the canonical merged order: by time, left first on equal time.
  const auto& l = result.cameras[0];
  const auto& r = result.cameras[1];
  std::vector<Event> merged;
  std::vector<float> truth;
  merged.reserve(l.events.size() + r.events.size());
  size_t i = 0, j = 0;
  while (i < l.events.size() || j < r.events.size()) {
    const bool take_left =
        j == r.events.size() || (i < l.events.size() && l.events[i].t_us <= r.events[j].t_us);
    const auto& cam = take_left ? l : r;
    size_t& k = take_left ? i : j;
    merged.push_back(cam.events[k]);
    truth.push_back(cam.ground_truth[k]);
    ++k;
  }
  auto writer = open_writer(paths.truth, StreamFormat::text,
                            {.camera_column = true, .ground_truth_column = true});
  writer->write(merged, truth);
  writer->finish();
}

}  // namespace threefold
