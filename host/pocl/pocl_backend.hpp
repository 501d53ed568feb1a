#pragma once
// The PoCL build behind the launch seam: a kernel file written through the portability header
// built at run time by the OpenCL runtime. Channels and host pipes are rings in global memory
// (kernels/hls/hls.h); the host's pipe ends are feeder and drain kernels. Kernels joined by
// rings run concurrently on separate queues, or, when the device has too few worker threads (or
// when asked), one after the other with rings sized for a whole invocation. Launches start at
// the next finish() or host-pipe read, once the host has written its stream values.
#include <memory>

#include "backends/kernel_backend.hpp"
#include "backends/portable_program.hpp"

namespace threefold {

enum class PoclMode { automatic, concurrent, sequential };

std::unique_ptr<KernelBackend> make_pocl_backend(const PortableProgram& program,
                                                 PoclMode mode = PoclMode::automatic);

}  // namespace threefold
