#pragma once
// The golden build of a kernel file: its entry shim compiled as C++ with the design's
// compile-time parameters (-D NAME=VALUE), cached by a hash of everything that goes into it,
// and loaded into the process.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace threefold {

using KernelDefines = std::map<std::string, std::string>;

// Where kernels/ and host/ are at run time: $THREEFOLD_SOURCE_DIR, else the build's source tree.
std::filesystem::path threefold_source_dir();
// A hash of every file under kernels/ (the kernel files and every header they can include), for
// cache keys that go stale with any of them.
uint64_t kernel_sources_hash(uint64_t seed = 1469598103934665603ull);
// $THREEFOLD_CACHE_DIR, else $XDG_CACHE_HOME/threefold, else ~/.cache/threefold.
std::filesystem::path threefold_cache_dir();

class GoldenLibrary {
 public:
  // Compiles (or finds in the cache) host/golden/entries/<design>_entry.cpp. Throws with the
  // compiler's messages on failure.
  static std::shared_ptr<GoldenLibrary> load(const std::string& design,
                                             const KernelDefines& defines);
  ~GoldenLibrary();

  template <typename Fn>
  Fn* function(const char* name) const {
    return reinterpret_cast<Fn*>(symbol(name));
  }
  const std::filesystem::path& path() const { return path_; }
  bool was_cached() const { return was_cached_; }

 private:
  GoldenLibrary(std::filesystem::path path, void* handle, bool cached)
      : path_(std::move(path)), handle_(handle), was_cached_(cached) {}
  void* symbol(const char* name) const;

  std::filesystem::path path_;
  void* handle_;
  bool was_cached_;
};

}  // namespace threefold
