#pragma once
// One lock for every call into the platform: host programs may call from several threads, and
// the builds underneath run one set of kernels at a time anyway.
#include <mutex>
#include <vector>

#include "platform/opencl_api.hpp"

namespace threefold::platform {

std::recursive_mutex& api_mutex();
// The contexts not released yet (their reports are printed at exit).
std::vector<cl_context>& live_contexts();

}  // namespace threefold::platform
