// The two symbols through which an ICD loader (ocl-icd) finds the threefold platform; every
// other call reaches it through the dispatch table of the objects it hands out.
#include "platform/api_install.hpp"

extern "C" {

__attribute__((visibility("default"))) CL_API_ENTRY cl_int CL_API_CALL
clIcdGetPlatformIDsKHR(cl_uint num_entries, cl_platform_id* platforms, cl_uint* num_platforms) {
  return threefold::platform::dispatch_table()->clGetPlatformIDs(num_entries, platforms,
                                                                 num_platforms);
}

__attribute__((visibility("default"))) CL_API_ENTRY void* CL_API_CALL
clGetExtensionFunctionAddress(const char* name) {
  return name ? threefold::platform::extension_function(name) : nullptr;
}
}
