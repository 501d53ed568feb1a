#pragma once
// Turns the rendered scene into events of both cameras, with ground-truth disparity per event.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "io/event.hpp"
#include "io/stream_format.hpp"
#include "sim/sim_config.hpp"

namespace threefold {

struct SimulatedCamera {
  std::vector<Event> events;        // sorted by time
  std::vector<float> ground_truth;  // disparity per event; NaN for noise events
  uint64_t noise_events = 0;
  uint64_t dropped_by_readout = 0;
  uint64_t suppressed_by_refractory = 0;
};

struct SimulationResult {
  std::array<SimulatedCamera, 2> cameras;
};

// `progress(fraction)` is called now and then; may be empty.
SimulationResult simulate(const SimConfig& config,
                          const std::function<void(double)>& progress = {});

struct SimOutputPaths {
  std::filesystem::path left, right, truth;
};
// Writes left and right DAT files (`layout` dat_legacy or dat_cd) and the ground truth as a
// stereo text file `t x y p camera disparity` in the canonical merged order.
void write_simulation(const SimulationResult& result, const SimConfig& config,
                      const SimOutputPaths& paths, StreamFormat layout);

}  // namespace threefold
