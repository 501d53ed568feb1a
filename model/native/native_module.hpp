#pragma once
// The model build's code: the kernel's IR after the HLS transforms (the same IR the estimator
// reads), retargeted to the host CPU, compiled by llc-15 and loaded into the process. The timed
// build is first instrumented with the estimator's timing (native/instrument.hpp). Cached by a
// hash of the kernel sources, the defines, the build and the shim.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "support/shared_object.hpp"

namespace llvm {
class Module;
}

namespace threefold::model {

enum class NativeBuild { untimed, timed };

// The native code of a kernel module: a loaded shared object.
using NativeModule = SharedObject;

// A design of kernels/stereo/.
std::shared_ptr<NativeModule> load_design_module(const std::string& design,
                                                 const std::map<std::string, std::string>& defines,
                                                 NativeBuild build = NativeBuild::untimed);
// Any kernel file written against the portability header (tests).
std::shared_ptr<NativeModule> load_kernel_module(const std::filesystem::path& source,
                                                 const std::map<std::string, std::string>& defines,
                                                 NativeBuild build);

// SPIR IR made host code: target, data layout, C calling conventions, unwind tables (a runtime
// ends a deadlocked kernel by throwing through its frames).
void retarget_to_host(llvm::Module& module);

// Writes `module` (already retargeted) as `stem`.bc, compiles it with llc-15 -O2 and links it
// with the C files `shims` (gcc -fexceptions) into `stem`.so.
void compile_to_shared_object(llvm::Module& module, const std::filesystem::path& stem,
                              const std::vector<std::filesystem::path>& shims);

}  // namespace threefold::model
