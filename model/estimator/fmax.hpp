#pragma once
// The clock estimate: a kernel's fmax is its slowest pipeline stage (an operation's delay, the
// routing its fanout needs and the register setup), the slowest loop-carried dependence chained
// into a loop's II (LoopEstimate::recurrence_fmax_mhz) or the board's kernel clock limit,
// whichever is lowest; a design's is its slowest kernel's. Internal to the estimator.
#include "estimator/analysis.hpp"
#include "estimator/estimate.hpp"

namespace llvm {
class Function;
class Instruction;
}  // namespace llvm

namespace threefold::model::detail {

// An operation's delay plus the routing its fanout needs (0 for what the cost model does not
// price); a stage adds the register setup.
double operation_delay_ns(const llvm::Instruction& inst, const Analysis& a);

// k.fmax_mhz and k.fmax_reason.
void estimate_kernel_fmax(const llvm::Function& f, const Analysis& a, KernelEstimate& k);

// d.fmax_mhz and d.fmax_reason, from d.kernels.
void estimate_design_fmax(const Device& device, DesignEstimate& d);

}  // namespace threefold::model::detail
