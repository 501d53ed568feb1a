#pragma once
// aoc builds a kernel that calls no work-item function (get_global_id(), get_local_id(), ...,
// barrier()) as a single work-item kernel, attribute or not (Intel FPGA SDK for OpenCL Best
// Practices Guide 18.1, 2.8.1): its loops are pipelined, its private arrays are memories.
namespace llvm {
class Module;
}

namespace threefold::model {

struct SdkProgram;

// The OpenCL work-item functions as clang mangles them for spir64, each with the
// runtime::WorkItemQuery it answers; and the barriers. The native builds give them bodies.
struct WorkItemFunction {
  const char* name;
  int query;
};
inline constexpr WorkItemFunction work_item_functions[] = {
    {"_Z13get_global_idj", 0},     {"_Z12get_local_idj", 1},   {"_Z12get_group_idj", 2},
    {"_Z15get_global_sizej", 3},   {"_Z14get_local_sizej", 4}, {"_Z14get_num_groupsj", 5},
    {"_Z17get_global_offsetj", 6}, {"_Z12get_work_dimv", 7},
};
inline constexpr const char* barrier_functions[] = {"_Z7barrierj", "_Z18work_group_barrierj",
                                                    "_Z18work_group_barrierj12memory_scope"};

// Sets each kernel's uses_work_item_functions from the front end's IR (the kernel and every
// function it calls).
void infer_single_work_items(const llvm::Module& module, SdkProgram& program);

}  // namespace threefold::model
