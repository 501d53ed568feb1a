#pragma once
// The arguments and launches the designs' host programs hand the launch seam: an int buffer, an
// int value, a host pipe, a single-work-item launch on a queue.
#include <cstdint>
#include <string>
#include <vector>

#include "backends/kernel_backend.hpp"

namespace threefold {

// `data` bound to a __global int* parameter (it must outlive the launch).
KernelArg buffer_arg(std::vector<int32_t>& data, const char* name);
// The same for a buffer the kernels only read (an input) or whose contents before the launch do
// not matter (an output): what a host program copies one way only.
KernelArg input_arg(std::vector<int32_t>& data, const char* name);
KernelArg output_arg(std::vector<int32_t>& data, const char* name);
KernelArg int_arg(int32_t value);
// A host pipe parameter, by the name its HostStream binds.
KernelArg pipe_arg(const char* name);
// A single-work-item launch.
KernelLaunch task(std::string kernel, std::vector<KernelArg> args, int queue = 0);

}  // namespace threefold
