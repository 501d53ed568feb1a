#pragma once
// The golden backend of the seed designs: the kernel files compiled as C++ (GoldenLibrary).
#include <memory>

#include "backends/design_kernels.hpp"

namespace threefold {

std::unique_ptr<DesignKernels> make_golden_kernels(Design design, const KernelConfig& config);

}  // namespace threefold
