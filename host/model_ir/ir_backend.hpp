#pragma once
// The model build's kernels behind the launch seam, run natively and untimed, one after the
// other in dataflow order over unbounded channels (launches run at the next finish() or
// host-pipe read). Proves the IR the estimator analyses computes the same events as the golden
// build.
#include <memory>

#include "backends/kernel_backend.hpp"
#include "backends/portable_program.hpp"

namespace threefold::model {

std::unique_ptr<KernelBackend> make_ir_backend(const PortableProgram& program);

}  // namespace threefold::model
