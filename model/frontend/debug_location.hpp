#pragma once
// Source lines in IR, as reports print them.
#include <string>

namespace llvm {
class DebugLoc;
}

namespace threefold::model {

// "file.cl:42" of an instruction's or loop's debug location, "?" without one.
std::string location_of(const llvm::DebugLoc& loc);

}  // namespace threefold::model
