#pragma once
// An SDK module made ready for the estimator and the cycle model: compute units replicated
// (each copy with its own get_compute_id()), the SDK's loop pragmas attached to their loops,
// then the HLS-style transformations of kernel_ir.hpp (inlining, unrolling as asked).
#include "frontend/sdk_frontend.hpp"

namespace threefold::model {

// Loop metadata the estimator reads: "threefold.ii" (i32 N) from `#pragma ii N`,
// "threefold.disable_pipelining" from `#pragma disable_loop_pipelining`, "threefold.ivdep".
inline constexpr const char* loop_ii_metadata = "threefold.ii";
inline constexpr const char* loop_no_pipelining_metadata = "threefold.disable_pipelining";
inline constexpr const char* loop_ivdep_metadata = "threefold.ivdep";

// Kernel facts the estimator reads off the IR, attached from the SdkProgram before compute units
// are replicated (so that every copy carries them). On a kernel function:
//   "threefold.ndrange" (no operands): an NDRange kernel (not single-work-item);
//   "threefold.simd_work_items" (i32 N), "threefold.work_group_size" (i64 work-items: the
//   product of reqd_work_group_size, else max_work_group_size; absent when neither is given);
//   "threefold.local_mem_size" (i64 bytes per argument, 0 where none is given).
// On a memory's global variable or alloca, "threefold.memory_attributes": one tuple per
// attribute, (name, values...), e.g. !{!{!"numbanks", i64 4}, !{!"doublepump"}}.
inline constexpr const char* kernel_ndrange_metadata = "threefold.ndrange";
inline constexpr const char* kernel_simd_metadata = "threefold.simd_work_items";
inline constexpr const char* kernel_work_group_size_metadata = "threefold.work_group_size";
// scheduler_target_fmax_mhz(N): one i32 operand, N.
inline constexpr const char* kernel_target_fmax_metadata = "threefold.scheduler_target_fmax_mhz";
inline constexpr const char* kernel_local_mem_size_metadata = "threefold.local_mem_size";
inline constexpr const char* memory_attributes_metadata = "threefold.memory_attributes";
void attach_kernel_attributes(llvm::Module& module, const SdkProgram& program);

// Attaches the recorded loop pragmas: each to the first loop that starts after it in its file.
// Throws FrontendError for a pragma that precedes no loop.
void attach_loop_pragmas(llvm::Module& module, const SdkProgram& program);

void prepare_for_hls(SdkModule& module);

}  // namespace threefold::model
