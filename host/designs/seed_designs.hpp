#pragma once
// The host programs of the seed's designs (DESIGN 3), written once against DesignKernels: what
// the paper's host did around its kernels (packets, per-camera or merged invocations, streaming),
// then level production and disparity with the software reference's own code.
#include <string>
#include <vector>

#include "backends/design_kernels.hpp"
#include "stereo/software_pipeline.hpp"

namespace threefold {

struct DesignRun {
  Design design;
  std::string device_stage;               // "aggregated" or "levels": what the device returned
  std::vector<PixelEvent> device_events;  // in the order the host received them
  std::vector<DisparityEvent> disparities;
  StageCounts counts;
  uint64_t kernel_invocations = 0;
  double wall_s = 0;
  bool canonical_order = false;  // the host feeds the disparity stage in the canonical order
};


// `events` in the canonical merged order. Throws std::runtime_error when a timestamp does not
// fit the kernels' 32-bit times.
DesignRun run_seed_design(Design design, DesignKernels& kernels, std::span<const Event> events,
                          const StereoParams& params, size_t packet_events = default_packet_events);

}  // namespace threefold
