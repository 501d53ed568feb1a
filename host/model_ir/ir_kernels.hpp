#pragma once
// The model build's kernels run natively and untimed, one after the other in dataflow order over
// unbounded channels: the first step of the cycle model (issue 6), which will run the same code
// as SystemC threads on bounded FIFOs. Proves the IR the estimator analyses computes the same
// events as the golden build.
#include <memory>

#include "backends/design_kernels.hpp"

namespace threefold::model {

std::unique_ptr<DesignKernels> make_ir_kernels(Design design, const KernelConfig& config);

}  // namespace threefold::model
