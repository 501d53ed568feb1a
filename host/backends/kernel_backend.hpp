#pragma once
// The launch seam (DESIGN 7, 8): what every host program - a testbench file's, and in time the
// seed designs' - asks of a build. "Launch kernel K with these arguments on queue Q; wait."
// Buffers are host memory the kernels see as __global pointers (the native builds share the
// process; an OpenCL build copies them in and out around the run).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "runtime/work_item_executor.hpp"

namespace threefold {

struct KernelArg {
  enum class Kind { buffer, value, local_bytes, host_pipe } kind = Kind::value;
  std::span<std::byte> buffer;      // buffer: the host memory bound to the parameter
  std::string name;                 // buffer or host pipe: its name, for reports
  uint64_t element_bytes = 1;       // buffer: its element size, for out-of-bounds reports
  std::vector<std::byte> value;     // value: the parameter's bytes (scalar, vector, struct)
  uint64_t local_bytes = 0;         // local_bytes: a __local pointer's size per work-group
};

struct KernelLaunch {
  std::string kernel;
  std::vector<KernelArg> args;           // in parameter order
  std::optional<runtime::NdRange> range;  // nullopt: a single-work-item launch
  int queue = 0;                          // launches on one queue run in order
};

// A host pipe argument or an io("name") channel, fed by the host before the kernels run
// (`host_writes`) or drained by it after they end.
struct HostStream {
  std::string name;           // host pipe: the parameter's name; io channel: its io("name")
  bool host_writes = true;
  int value_bytes = 4;        // bytes per value
  std::vector<std::byte> input;  // host_writes: the values, back to back
  uint64_t count = 0;         // !host_writes: how many values the host reads at most
};

struct BackendResult {
  std::map<std::string, std::vector<std::byte>> stream_outputs;  // by HostStream name
  std::vector<std::string> warnings;  // values left in channels, ...
  std::map<std::string, int> channel_max_fill;
  uint64_t cycles = 0;  // the cycle model only: cycles from the first launch to the end
  double clock_mhz = 0;
};

class KernelBackend {
 public:
  virtual ~KernelBackend() = default;
  virtual void bind_stream(const HostStream& stream) = 0;
  virtual void launch(const KernelLaunch& launch) = 0;
  // Every launch so far has finished and the autorun kernels wait on empty channels. Throws the
  // runtime's DeadlockError or TimeoutError (golden) / model::DeadlockError (model).
  virtual BackendResult wait() = 0;
  virtual std::string execution_mode() const = 0;
};

}  // namespace threefold
