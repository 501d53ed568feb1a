#pragma once
// Each part of the platform's OpenCL API puts its functions into the dispatch table; what no
// part puts there answers CL_INVALID_OPERATION and says once which call it was.
#include <string>
#include <vector>

#include "platform/opencl_api.hpp"

namespace threefold::platform {

void install_platform_api(cl_icd_dispatch& table);   // platform, devices, extensions
void install_context_api(cl_icd_dispatch& table);    // contexts, queues, clFlush, clFinish
void install_memory_api(cl_icd_dispatch& table);     // buffers and their transfers
void install_program_api(cl_icd_dispatch& table);    // programs, kernels, arguments
void install_enqueue_api(cl_icd_dispatch& table);    // launches, markers, barriers, events
void install_host_pipe_api(cl_icd_dispatch& table);  // pipes (the host pipe calls: below)

struct ApiEntry {
  std::string name;
  bool supported = false;
};
// Every entry of the dispatch table (cl_icd.h's order) and whether the platform implements it.
std::vector<ApiEntry> api_entries();

// clGetExtensionFunctionAddress[ForPlatform]: the platform's extension functions by name.
void* extension_function(const char* name);
// clReadPipeIntelFPGA and clWritePipeIntelFPGA by name, else nullptr.
void* host_pipe_extension_function(const char* name);
// The SDK's extension functions a host program may ask for, and whether the platform has each.
std::vector<ApiEntry> extension_entries();

}  // namespace threefold::platform
