#pragma once
// Channel operations in the IR. The prelude's built-ins arrive as calls that pass the channel's
// address, a pointer to a private temporary and its size; lower_channel_calls makes them typed
// operations on values, which the estimator prices and scalar promotion sees through:
//
//   T        tf.channel.read.<T>(ptr addrspace(1) channel)
//   {T, i1}  tf.channel.read_nb.<T>(ptr addrspace(1) channel)
//   void     tf.channel.write.<T>(ptr addrspace(1) channel, T value)
//   i1       tf.channel.write_nb.<T>(ptr addrspace(1) channel, T value)
//
// Host pipes (read_pipe / write_pipe on an intel_host_accessible argument) become the same
// operations on the argument; blocking unless the argument lacks the `blocking` attribute.
// A native build then turns each typed operation back into one runtime call carrying a site
// number (lower_channel_ops_to_runtime), so a report can name the call's kernel and line.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace llvm {
class CallInst;
class Function;
class Module;
class Value;
}  // namespace llvm

namespace threefold::model {

struct SdkProgram;

enum class ChannelOp { read, read_nb, write, write_nb };
const char* channel_op_name(ChannelOp op);  // "read", "non-blocking read", ...

// Also marks each channel's global with !threefold.channel !{i32 depth, i64 payload bytes}.
void lower_channel_calls(llvm::Module& module, const SdkProgram& program);
inline constexpr const char* channel_metadata = "threefold.channel";

// The typed operation a call performs, if it is one.
std::optional<ChannelOp> channel_op_of(const llvm::CallInst& call);

// What a channel operation's first operand points at, once constants are folded.
struct ChannelTarget {
  std::string channel;              // a program-scope channel, or a kernel argument's name
  std::optional<uint64_t> element;  // flat index into a channel array; nullopt: not constant
  bool argument = false;            // a host pipe (a kernel argument)
  uint64_t payload_bytes = 0;
};
ChannelTarget channel_target(const llvm::CallInst& call, const SdkProgram& program);

// Kernels with num_compute_units(N): N copies named "<kernel>.cu<i>", each with its
// get_compute_id() folded to its own index; the original kernel is removed. Returns the names
// of the copies in order, per original kernel.
void replicate_compute_units(llvm::Module& module, const SdkProgram& program);
std::string compute_unit_name(const std::string& kernel, int index);

// One runtime call per typed operation:
//   i32 tf_rt_channel(i32 op, ptr channel, ptr value, i32 bytes, i32 site)   (1: done)
// and a table of the sites, in site order: (function, operation, channel, location).
struct RuntimeSite {
  std::string function, operation, channel, location;
  bool argument = false;
};
std::vector<RuntimeSite> lower_channel_ops_to_runtime(llvm::Module& module,
                                                      const SdkProgram& program);
inline constexpr const char* runtime_channel_fn = "tf_rt_channel";

}  // namespace threefold::model
