#pragma once
// The seed's designs (DESIGN 3), each defined once: its kernel file, what its device returns, and
// its host program - what the paper's host did around its kernels (packets, per-camera or merged
// invocations, streaming), then level production and disparity with the software reference's
// own code. The host programs drive every build through the launch seam (KernelBackend); every
// list of designs (CLI choices, test parameters, CMake) comes from kernels/stereo/DESIGNS.
#include <array>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "backends/kernel_backend.hpp"
#include "designs/design_config.hpp"
#include "designs/device_time.hpp"
#include "designs/event_packets.hpp"
#include "stereo/software_pipeline.hpp"

namespace threefold {

struct DesignRun {
  std::string design;                       // a seed design's name, or "streaming"
  std::string device_stage;                 // "aggregated" or "levels": what the device returned
  std::vector<PixelEvent> device_events;    // in the order the host received them (if kept)
  std::vector<DisparityEvent> disparities;  // (if not streamed to DesignOutputs::disparities)
  StageCounts counts;
  std::array<uint64_t, 2> device_events_per_camera{};  // what the device returned, left, right
  uint64_t kernel_invocations = 0;
  double wall_s = 0;
  bool canonical_order = false;  // the host feeds the disparity stage in the canonical order
  BackendResult backend;         // what the build reported at the end (channel fills, warnings)
};

// Where a run's events go. By default both kinds are kept in DesignRun; a stream of any length
// runs in bounded memory with a disparity sink and without the device's events.
struct DesignOutputs {
  std::function<void(std::span<const DisparityEvent>)> disparities;  // events as they come
  bool keep_device_events = true;
};

// What a host program is given: the stream in the canonical merged order, packet by packet.
struct SeedProgramInput {
  EventPackets& packets;
  const StereoParams& params;
  DeviceTimeUnwrapper& device_times;  // full times of what the device returns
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

// A seed design's host program over `packets`. `window` is the check of the same stream
// (DeviceTimeWindow) made before: a stream that does not fit the kernels' epochs of device time
// was refused then, before anything ran.
DesignRun run_seed_design(Design design, KernelBackend& backend, EventPackets& packets,
                          const DeviceTimeWindow& window, const StereoParams& params,
                          const DesignOutputs& outputs = {});

}  // namespace threefold
