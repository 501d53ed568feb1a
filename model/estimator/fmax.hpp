#pragma once
// The clock estimate: a kernel's fmax is its slowest pipeline stage (an operation's delay, the
// routing its fanout needs and the register setup) or the board's kernel clock limit, whichever
// is lower; a design's is its slowest kernel's. Internal to the estimator.
#include "estimator/analysis.hpp"
#include "estimator/estimate.hpp"

namespace llvm {
class Function;
}

namespace threefold::model::detail {

// k.fmax_mhz and k.fmax_reason.
void estimate_kernel_fmax(const llvm::Function& f, const Analysis& a, KernelEstimate& k);

// d.fmax_mhz and d.fmax_reason, from d.kernels.
void estimate_design_fmax(const Device& device, DesignEstimate& d);

}  // namespace threefold::model::detail
