#pragma once
// The private arrays the SDK builds as on-chip memories keep their contents between a
// single-work-item kernel's invocations (the memory is the kernel's, not a stack frame's); the
// seed's simple design relies on it, and so may users' kernels. The native builds give each such
// array a storage of its own in two steps: mark_kernel_memories on the front end's IR (so an
// array a helper function brings in by inlining is not one), then, once the estimator and the
// timing instrumentation have seen them as private arrays, make_kernel_memories_persistent.
// Arrays of kernels with several compute units stay on the stack (golden runs every unit through
// one function): not kept between invocations there yet.
#include <cstdint>
#include <string>
#include <vector>

namespace llvm {
class Module;
}

namespace threefold::model {

struct SdkProgram;

struct KernelMemory {
  std::string symbol;  // the storage's symbol in the native build
  uint64_t bytes = 0;
};

// Marks the entry-block array allocas of more than `register_limit_bytes` (the SDK keeps smaller
// ones in registers) in single-work-item, single-compute-unit kernels.
void mark_kernel_memories(llvm::Module& module, const SdkProgram& program,
                          double register_limit_bytes);
// Replaces each marked alloca (and its copies in compute-unit clones) with an internal global.
std::vector<KernelMemory> make_kernel_memories_persistent(llvm::Module& module);

}  // namespace threefold::model
