#pragma once
// The one build-cache-and-load mechanism of the native builds (golden C++, kernel IR through
// llc): a shared object built once per cache key into the cache folder, under a private name
// then renamed (concurrent runs never load a half-written file), and loaded with dlopen. A key
// already loaded in this process is shared.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace threefold {

class SharedObject {
 public:
  // `build(stem)` must write `stem` + ".so" (it may use other files beside it with the same
  // stem; they are removed afterwards). `folder` is a subfolder of the cache ("golden", "model").
  // Throws what `build` throws, or std::runtime_error when the file cannot be loaded.
  static std::shared_ptr<SharedObject> load_or_build(
      const std::string& folder, const std::string& key,
      const std::function<void(const std::filesystem::path& stem)>& build);
  ~SharedObject();
  SharedObject(const SharedObject&) = delete;
  SharedObject& operator=(const SharedObject&) = delete;

  // The symbol's address; std::runtime_error naming the file when it is missing.
  void* symbol(const char* name) const;
  // nullptr when missing.
  void* find_symbol(const char* name) const;
  template <typename Fn>
  Fn* function(const char* name) const {
    return reinterpret_cast<Fn*>(symbol(name));
  }
  const std::filesystem::path& path() const { return path_; }
  bool was_cached() const { return was_cached_; }

 private:
  SharedObject(std::filesystem::path path, void* handle, bool cached)
      : path_(std::move(path)), handle_(handle), was_cached_(cached) {}
  std::filesystem::path path_;
  void* handle_;
  bool was_cached_;
};

}  // namespace threefold
