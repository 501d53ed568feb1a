#pragma once
// The seed's designs (DESIGN 3), each defined once: its kernel file, what its device returns, and
// its host program - what the paper's host did around its kernels (packets, per-camera or merged
// invocations, streaming), then level production and disparity with the software reference's
// own code. The host programs drive every build through the launch seam (KernelBackend); every
// list of designs (CLI choices, test parameters, CMake) comes from kernels/stereo/DESIGNS.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "backends/kernel_backend.hpp"
#include "designs/design_config.hpp"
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
  BackendResult backend;         // what the build reported at the end (channel fills, warnings)
};

// What a host program is given: the stream in the canonical merged order, cut into packets.
struct SeedProgramInput {
  std::span<const Event> events;
  const StereoParams& params;
  size_t packet_events;
  DeviceTimeUnwrapper& device_times;  // full times of what the device returns
  size_t packets() const;             // at least one, even for an empty stream
  std::span<const Event> packet(size_t k) const;
  int32_t deadline_us() const { return int32_t(params.deadline_us); }
};

class SeedHost;
struct SeedDesign {
  Design design;
  std::string_view kernel_file;      // under kernels/
  std::vector<std::string> kernels;  // the kernels its host program launches
  std::string_view device_stage;     // "aggregated" or "levels"
  bool canonical_order;              // the host feeds disparity in the canonical order (DESIGN 2.4)
  int concurrent_kernels;            // kernels that must run at the same time (channels)
  void (*host_program)(SeedHost& host, const SeedProgramInput& input, DesignRun& run);
};
const SeedDesign& seed_design(Design design);

// Throws std::runtime_error when the stream does not fit the kernels' epochs of device time
// (check_device_time_window).
DesignRun run_seed_design(Design design, KernelBackend& backend, std::span<const Event> events,
                          const StereoParams& params, size_t packet_events = default_packet_events);

}  // namespace threefold
