#include "frontend/debug_location.hpp"

#include <fmt/format.h>
#include <llvm/IR/DebugInfoMetadata.h>
#include <llvm/IR/DebugLoc.h>

#include <filesystem>

namespace threefold::model {

std::string location_of(const llvm::DebugLoc& loc) {
  if (!loc) return "?";
  auto* scope = llvm::cast<llvm::DIScope>(loc.getScope());
  return fmt::format("{}:{}", std::filesystem::path(scope->getFilename().str()).filename().string(),
                     loc.getLine());
}

}  // namespace threefold::model
