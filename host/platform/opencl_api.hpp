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

namespace threefold::platform {

// The platform's one dispatch table, filled on first use (dispatch_table.cpp).
cl_icd_dispatch* dispatch_table();

}  // namespace threefold::platform
