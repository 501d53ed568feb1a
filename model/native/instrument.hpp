#pragma once
// The cycle model's instrumentation (DESIGN 4.2): the kernel IR the estimator reads, given the
// estimator's timing as code. Each pipelined loop iteration adds its II to the module's cycle
// counter, each loop invocation adds its latency once (on the edges that leave it), a kernel
// invocation adds the latency of its straight-line code; each global-memory access adds its
// bytes to a byte counter; each channel call carries the number of its site, so the runtime
// can say which kernel, channel and source line a blocked call is.
#include <set>
#include <string>
#include <vector>

namespace llvm {
class Module;
}

namespace threefold::model {

struct DesignEstimate;

// Names the runtime finds in the compiled module.
inline constexpr const char* cycles_counter_symbol = "tf_model_cycles";
inline constexpr const char* global_bytes_counter_symbol = "tf_model_global_bytes";
inline constexpr const char* timing_table_symbol = "tf_model_timing";  // JSON, NUL-terminated
inline constexpr const char* channel_read_at_fn = "tf_model_channel_read_at";
inline constexpr const char* channel_write_at_fn = "tf_model_channel_write_at";
// Called from a loop latch once the cycles counted since the last synchronisation pass
// yield_interval_cycles: a kernel that loops without channel operations still lets simulated
// time advance (and --max-cycles end it). Its argument indexes the table's "loop_sites".
inline constexpr const char* yield_fn = "tf_model_yield";
inline constexpr uint64_t yield_interval_cycles = uint64_t(1) << 20;

struct ChannelSite {
  std::string kernel, channel, operation, location;  // operation: "read" or "write"
  bool host_pipe = false;                            // a kernel argument: the host is the other end
};

// Instruments `module` (SPIR, after the HLS transforms, before retargeting) in place and embeds
// the timing table: {"fmax_mhz", "sites": [ChannelSite...], "kernels": [{name, loops...}]}.
// Returns the table's text.
// Kernels in `ndrange_functions` get no straight-line latency at entry: their work-items share
// one pipeline, so the runtime adds one issue cycle per work-item (per SIMD lane group) and the
// latency once per drain (the range's end, each barrier).
std::string instrument_for_timing(llvm::Module& module, const DesignEstimate& estimate,
                                  const std::set<std::string>& ndrange_functions = {});

}  // namespace threefold::model
