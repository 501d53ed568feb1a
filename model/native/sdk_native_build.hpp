#pragma once
// The native builds of a user's kernel file (DESIGN 7), from the SDK front end's IR:
//   golden  the front end's IR as clang made it: channel built-ins lowered to runtime calls and
//           nothing else of threefold's (no inlining, unrolling, compute-unit copies or other HLS
//           transformation), so a bug there cannot hide in every build at once; compute ids
//           and work-item ids are answered at run time;
//   ir      after prepare_for_hls (compute units replicated, HLS transforms), untimed;
//   timed   the ir build instrumented with the estimator's timing for the cycle model.
// The OpenCL built-ins come from PoCL's kernel library (the generic x86-64 one), linked in where
// used, so golden and pocl agree on math; the work-item functions, barrier() and the channel
// operations call the shim (model/native/sdk_shim.c), bound to a runtime with bind(). Each
// kernel (and each compute-unit copy in ir and timed) gets an entry point
// `void tf_launch.<function>(void** args)`: args[i] points at parameter i's value (for a
// pointer, at the pointer; for a by-value struct, at the struct). Cached like every native
// build, by a hash of the kernel file, its includes' folders, the defines, the build and the
// shim; the front end runs every time (it is fast) for the program's description.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "frontend/channel_lowering.hpp"
#include "frontend/sdk_frontend.hpp"
#include "native/instrument.hpp"
#include "native/kernel_memories.hpp"
#include "support/shared_object.hpp"

namespace threefold::model {

enum class SdkBuild { golden, ir, timed };
std::string_view sdk_build_name(SdkBuild build);

// One kernel function of the build: a kernel, or one compute-unit copy of it.
struct SdkEntry {
  std::string function;  // "consumer" or "consumer.cu2"
  std::string kernel;    // the kernel in the source
  int compute_unit = 0;  // its index; golden: always 0 (compute ids come at run time)
  std::string launch_symbol;
};

// A load or store through a kernel's __global pointer parameter (checked at run time).
// A checked load, store or integer division (tf_sdk_bounds_check's and
// tf_sdk_division_check's site).
struct SdkAccessSite {
  std::string function, parameter, location;  // the kernel or helper; parameter: "" for a division
  bool store = false;
  bool helper = false;  // a helper function (golden does not inline them)
};

struct SdkNative {
  std::shared_ptr<SharedObject> object;
  SdkProgram program;
  SdkBuild build = SdkBuild::golden;
  std::vector<RuntimeSite> sites;
  std::vector<SdkEntry> entries;
  bool uses_barriers = false;                 // some kernel calls barrier()
  std::vector<SdkAccessSite> access_sites;    // what tf_sdk_bounds_check's site indexes
  std::vector<KernelMemory> kernel_memories;  // private arrays kept between invocations
  // The kernel's entries (golden: one; ir and timed: one per compute unit).
  std::vector<const SdkEntry*> entries_of(const std::string& kernel) const;
  // The address of a program-scope channel (its first element).
  void* channel_address(const std::string& channel) const;
  // The runtime the shim forwards to.
  using ChannelFn = int (*)(int, void*, void*, int, int);
  using WorkItemFn = unsigned long (*)(int, unsigned);
  using BarrierFn = void (*)(unsigned);
  void bind(ChannelFn channel, WorkItemFn work_item, BarrierFn barrier) const;
  using BoundsCheckFn = void (*)(const void*, const void*, uint64_t, int);
  using DivisionCheckFn = void (*)(long, long, int, int, int);
  void bind_checks(BoundsCheckFn bounds, DivisionCheckFn division) const;
  // Zeroes the kernel memories: a run that must not see an earlier run's contents (each
  // build_sdk_native starts with them zeroed; a host program's runs keep them, as a board does).
  void reset_kernel_memories() const;
};

// tf_sdk_work_item's query for get_compute_id (the others are runtime::WorkItemQuery's).
inline constexpr int compute_id_query = 8;

// Throws FrontendError for the user's mistakes, std::runtime_error when a built-in the kernel
// calls is missing from the library ("built-in foo(float) is not available ...").
SdkNative build_sdk_native(const SdkSource& source, SdkBuild build);

}  // namespace threefold::model
