#pragma once
// The cycle model of a user's kernel file behind the launch seam: the HLS-transformed IR,
// timed (model/native/sdk_native_build.hpp), in CycleSim. Timing (see the README):
// - a single-work-item kernel counts its pipelined loops' II per iteration and their latency
//   per loop invocation, as for the seed designs;
// - an NDRange kernel's work-items enter its pipeline one per cycle per SIMD lane
//   (num_simd_work_items), each compute unit (work-group g on unit g mod N) side by side; the
//   pipeline's latency is added once when it drains: at the end of the range and at each
//   barrier (once per work-group);
// - a channel without a depth attribute is modelled with depth 1 (one register stage);
// - a host pipe has depth 16 (a guess: the board's host-pipe FIFOs are not documented here);
// - autorun kernels start with the run and stop once the host's launches have finished.
#include <map>
#include <memory>
#include <string>

#include "backends/kernel_backend.hpp"
#include "frontend/sdk_frontend.hpp"

namespace threefold::model {
struct SdkNative;
}

namespace threefold {

struct SdkModelOptions {
  double clock_mhz = 0;                  // 0: the estimated fmax
  std::map<std::string, int> depths;     // channel depth overrides by name ("ch[2]")
  uint64_t max_cycles = 0;               // 0: none; past it the run ends with RunawayError
  // Host-pipe transfer time per value, each direction (the board profile's host_pipe_ns_per_word;
  // 0: values move as fast as the pipe's FIFO takes them).
  double host_pipe_ns_per_word = 0;
};

std::unique_ptr<KernelBackend> make_sdk_model_backend(const model::SdkSource& source,
                                                      const SdkModelOptions& options);
// One timed build shared by many runs (a depth search).
std::unique_ptr<KernelBackend> make_sdk_model_backend(
    std::shared_ptr<const model::SdkNative> native, const SdkModelOptions& options);

}  // namespace threefold
