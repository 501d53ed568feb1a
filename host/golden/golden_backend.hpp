#pragma once
// The golden build behind the launch seam: kernel files written through the portability header
// compiled as C++ (golden_library.hpp). Kernels run to completion in dataflow order over
// unbounded channels: a launch runs at the next finish() or host-pipe read, in launch order.
#include <memory>

#include "backends/kernel_backend.hpp"
#include "backends/portable_program.hpp"

namespace threefold {

std::unique_ptr<KernelBackend> make_golden_backend(const PortableProgram& program);

}  // namespace threefold
