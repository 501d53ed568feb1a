#pragma once
// The private arrays of a single-work-item kernel keep their contents between its invocations,
// whether the SDK builds them as on-chip memories or, small, as registers: the storage is the
// kernel's, not a stack frame's, and nothing clears it. The seed's designs rely on it (a
// KERNEL_MEMORY of two ints read before it is written is a register array), and so may users'
// kernels; on the native builds an array read before it is written would otherwise read
// whatever the stack held, and a run's timing would change from one run to the next. The native
// builds give each such array a storage of its own in two steps: mark_kernel_memories on the front
// end's IR (so an array a helper function brings in by inlining is not one), then, once the
// estimator and the timing instrumentation have seen them as private arrays,
// make_kernel_memories_persistent. Arrays of kernels with several compute units stay on the stack
// (golden runs every unit through one function): not kept between invocations there yet.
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

// Marks the entry-block array allocas of single-work-item, single-compute-unit kernels.
void mark_kernel_memories(llvm::Module& module, const SdkProgram& program);
// Replaces each marked alloca (and its copies in compute-unit clones) with an internal global.
std::vector<KernelMemory> make_kernel_memories_persistent(llvm::Module& module);

}  // namespace threefold::model
