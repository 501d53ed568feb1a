#pragma once
// The golden build of a seed design: its entry shim compiled as C++ with the design's
// compile-time parameters (-D NAME=VALUE), cached by a hash of everything that goes into it,
// and loaded into the process.
#include <map>
#include <memory>
#include <string>

#include "support/shared_object.hpp"

namespace threefold {

using KernelDefines = std::map<std::string, std::string>;

// Compiles (or finds in the cache) host/golden/entries/<design>_entry.cpp. Throws with the
// compiler's messages on failure.
std::shared_ptr<SharedObject> load_golden_library(const std::string& design,
                                                  const KernelDefines& defines);

}  // namespace threefold
