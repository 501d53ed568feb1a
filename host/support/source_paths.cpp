#include "support/source_paths.hpp"

#include <cstdlib>

namespace threefold {

std::filesystem::path threefold_source_dir() {
  if (const char* dir = std::getenv("THREEFOLD_SOURCE_DIR")) return dir;
  return THREEFOLD_DEFAULT_SOURCE_DIR;
}

std::filesystem::path threefold_cache_dir() {
  if (const char* dir = std::getenv("THREEFOLD_CACHE_DIR")) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"))
    return std::filesystem::path(xdg) / "threefold";
  if (const char* home = std::getenv("HOME"))
    return std::filesystem::path(home) / ".cache" / "threefold";
  return std::filesystem::temp_directory_path() / "threefold-cache";
}

}  // namespace threefold
