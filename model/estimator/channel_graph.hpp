#pragma once
// The static channel checks of DESIGN 4.3 for any SDK kernel file: from the IR after the HLS
// transformations (so unrolled indices and get_compute_id() are constants), every channel
// operation with its kernel, channel element and line; then exactly one writer kernel and one
// reader kernel per channel element, channels never written or never read, and cycles in the
// channel graph (a warning: a cycle is legal, and deadlocks only with the wrong data).
#include <optional>
#include <string>
#include <vector>

namespace llvm {
class Module;
}

namespace threefold::model {

struct SdkProgram;

struct ChannelUse {
  std::string kernel;     // the IR kernel ("producer", "consumer.cu2")
  std::string operation;  // "read", "non-blocking read", "write", "non-blocking write"
  std::string channel;    // the channel element ("ch[2]") or the host pipe argument
  std::string location;   // file:line
  bool host_pipe = false;
  bool blocking = true;
  bool reads() const { return operation.find("read") != std::string::npos; }
};

struct CheckFinding {
  enum class Severity { warning, error } severity;
  std::string message;
};

struct ChannelGraph {
  std::vector<ChannelUse> uses;
  std::vector<CheckFinding> findings;
  std::vector<std::vector<std::string>> cycles;  // kernels around each cycle
  bool has_errors() const;
};

ChannelGraph check_channels(const llvm::Module& module, const SdkProgram& program);

// What aoc refuses to build, as `threefold check` reports it: HDL library functions without a C
// model and the channel rules' errors, one message each (empty: it builds). `module` is after
// prepare_for_hls.
std::vector<std::string> build_refusals(const llvm::Module& module, const SdkProgram& program);

// "consumer.cu2" -> "consumer[2]": how reports name a compute unit.
std::string display_kernel_name(const std::string& ir_name);

}  // namespace threefold::model
