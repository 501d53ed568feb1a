#pragma once
// The PoCL backend of the seed designs: the unmodified kernel files built at run time by the
// OpenCL runtime. Channels and host pipes are rings in global memory (kernels/hls/hls.h); kernels
// connected by them run concurrently on separate queues, or, when the device has too few worker
// threads (or when asked), one after the other with rings sized for a whole invocation.
#include <memory>

#include "backends/design_kernels.hpp"

namespace threefold {

enum class PoclMode { automatic, concurrent, sequential };

std::unique_ptr<DesignKernels> make_pocl_kernels(Design design, const KernelConfig& config,
                                                 PoclMode mode = PoclMode::automatic);

}  // namespace threefold
