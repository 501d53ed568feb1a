#pragma once
// The golden build of a kernel file written through the portability header: the file compiled
// as C++ by g++ with its compile-time parameters (-D NAME=VALUE), behind one C entry point per
// kernel (`tf_launch_<kernel>(void** args)`, hls/golden_runtime.hpp), cached by a hash of
// everything that goes into it, and loaded into the process.
#include <memory>

#include "backends/portable_program.hpp"
#include "support/shared_object.hpp"

namespace threefold {

// Throws with the compiler's messages on failure.
std::shared_ptr<SharedObject> load_golden_library(const PortableProgram& program);

}  // namespace threefold
