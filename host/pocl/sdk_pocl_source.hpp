#pragma once
// The program PoCL builds for a user's kernel file: no rewriting of the user's text, only
//
//   #include "<threefold>/host/pocl/sdk_pocl_prelude.h"   the SDK dialect as rings
//   #include "<the user's file>"                           unmodified
//   <epilogue generated from the front end's SdkProgram>
//
// except that a file in which the front end made a helper function's __local arrays static
// __global (aoc inlines helpers; clang refuses __local outside a kernel) is given as that text,
// after a #line naming the file, so diagnostics and __LINE__ stay the user's.
//
// The epilogue defines __tf_channel_index (a channel element's address to its ring: the
// channels' elements in declaration order, ring 0 first) and the kernels the host enqueues: per
// kernel a wrapper taking the run's rings as an extra first argument (PoCL builds each kernel
// into a shared object with its own program-scope variables, so each wrapper sets its copy of
// the prelude's ring pointer) that calls the user's kernel; for an autorun kernel, calls it
// again each time it returns until the host stops the run. The build options are the user's
// -D and -I (the kernel's folder first, as the front end and aoc take them) and -cl-std=CL2.0
// (program-scope variables, atomics with memory orders).
#include <string>

#include "frontend/sdk_frontend.hpp"

namespace threefold {

struct PoclProgramSource {
  std::string text;
  std::string options;
};

// Throws std::invalid_argument for what OpenCL build options cannot carry (a path or a define
// with white space or a quote), and for a rewritten file other than the main one.
PoclProgramSource make_pocl_program_source(const model::SdkSource& source,
                                           const model::SdkModule& module);

std::string pocl_launch_wrapper(const std::string& kernel);   // "__tf_launch_<kernel>"
std::string pocl_autorun_wrapper(const std::string& kernel);  // "__tf_autorun_<kernel>"

}  // namespace threefold
