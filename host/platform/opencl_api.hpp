#pragma once
// The OpenCL headers as the threefold platform compiles them: every API version's entry points
// declared (the dispatch table has them all), deprecated ones included.
#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 300
#endif
#define CL_USE_DEPRECATED_OPENCL_1_0_APIS
#define CL_USE_DEPRECATED_OPENCL_1_1_APIS
#define CL_USE_DEPRECATED_OPENCL_1_2_APIS
#define CL_USE_DEPRECATED_OPENCL_2_0_APIS
#include <CL/cl.h>
#include <CL/cl_ext.h>
#include <CL/cl_icd.h>

// The SDK's host pipe extension (cl_intel_fpga_host_pipe), which Khronos's headers lack: its
// error codes as the SDK's CL/cl_ext_intelfpga.h defines them.
#ifndef CL_PIPE_FULL
#define CL_PIPE_FULL -1111
#endif
#ifndef CL_PIPE_EMPTY
#define CL_PIPE_EMPTY -1112
#endif

namespace threefold::platform {

// The platform's one dispatch table, filled on first use (dispatch_table.cpp).
cl_icd_dispatch* dispatch_table();

}  // namespace threefold::platform
