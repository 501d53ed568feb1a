#include "support/shared_object.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <unistd.h>

#include <map>
#include <mutex>
#include <stdexcept>

#include "support/run_process.hpp"
#include "support/source_paths.hpp"

namespace threefold {

std::shared_ptr<SharedObject> SharedObject::load_or_build(
    const std::string& folder, const std::string& key,
    const std::function<void(const std::filesystem::path& stem)>& build) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<SharedObject>> loaded;
  const std::lock_guard lock(mutex);
  const std::string loaded_key = folder + "/" + key;
  if (auto existing = loaded[loaded_key].lock()) return existing;

  const auto dir = threefold_cache_dir() / folder;
  std::filesystem::create_directories(dir);
  const auto library = dir / (key + ".so");
  const bool cached = std::filesystem::exists(library);
  if (!cached) {
    const auto stem = dir / fmt::format("{}.{}", key, getpid());
    auto remove_work_files = [&] {
      for (const auto& entry : std::filesystem::directory_iterator(dir))
        if (entry.path().string().starts_with(stem.string() + "."))
          std::filesystem::remove(entry.path());
    };
    try {
      build(stem);
    } catch (...) {
      remove_work_files();
      throw;
    }
    std::filesystem::rename(stem.string() + ".so", library);
    remove_work_files();
  }
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle)
    throw std::runtime_error(fmt::format("{}: cannot load: {}", library.string(), dlerror()));
  std::shared_ptr<SharedObject> result(new SharedObject(library, handle, cached));
  loaded[loaded_key] = result;
  return result;
}

SharedObject::~SharedObject() {
  if (handle_) dlclose(handle_);
}

void* SharedObject::find_symbol(const char* name) const { return dlsym(handle_, name); }

void* SharedObject::symbol(const char* name) const {
  void* address = dlsym(handle_, name);
  if (!address) throw std::runtime_error(fmt::format("{}: no symbol {}", path_.string(), name));
  return address;
}

}  // namespace threefold
