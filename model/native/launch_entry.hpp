#pragma once
// The native builds' one calling convention for kernels: `void tf_launch.<kernel>(void** args)`,
// args[i] pointing at parameter i's value (host/backends/kernel_arguments.hpp lays them out).
#include <string>

namespace llvm {
class Function;
class Module;
}  // namespace llvm

namespace threefold::model {

bool is_kernel(const llvm::Function& f);  // an OpenCL kernel (SPIR kernel calling convention)
// Adds `symbol` calling `kernel` with its parameters loaded from args[i].
void add_launch_entry(llvm::Function& kernel, const std::string& symbol);
// One `tf_launch.<name>` per kernel of `module`.
void add_launch_entries(llvm::Module& module);

}  // namespace threefold::model
