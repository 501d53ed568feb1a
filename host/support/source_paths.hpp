#pragma once
// Where threefold finds its own files and keeps its build cache.
#include <filesystem>

namespace threefold {

// Where kernels/, host/ and model/ are at run time: $THREEFOLD_SOURCE_DIR, else the build's
// source tree.
std::filesystem::path threefold_source_dir();
// $THREEFOLD_CACHE_DIR, else $XDG_CACHE_HOME/threefold, else ~/.cache/threefold.
std::filesystem::path threefold_cache_dir();

}  // namespace threefold
