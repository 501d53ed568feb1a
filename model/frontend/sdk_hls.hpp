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

// Attaches the recorded loop pragmas: each to the first loop that starts after it in its file.
// Throws FrontendError for a pragma that precedes no loop.
void attach_loop_pragmas(llvm::Module& module, const SdkProgram& program);

void prepare_for_hls(SdkModule& module);

}  // namespace threefold::model
