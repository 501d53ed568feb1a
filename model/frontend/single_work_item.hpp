#pragma once
// aoc builds a kernel that calls no work-item function (get_global_id(), get_local_id(), ...,
// barrier()) as a single work-item kernel, attribute or not (Intel FPGA SDK for OpenCL Best
// Practices Guide 18.1, 2.8.1): its loops are pipelined, its private arrays are memories.
namespace llvm {
class Module;
}

namespace threefold::model {

struct SdkProgram;

// Sets each kernel's uses_work_item_functions from the front end's IR (the kernel and every
// function it calls).
void infer_single_work_items(const llvm::Module& module, SdkProgram& program);

}  // namespace threefold::model
