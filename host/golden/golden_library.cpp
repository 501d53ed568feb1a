#include "golden/golden_library.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace threefold {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", path.string()));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

uint64_t fnv1a(const std::string& text, uint64_t hash = 1469598103934665603ull) {
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

constexpr const char* compiler = "g++";
constexpr const char* compile_flags = "-std=c++17 -O3 -shared -fPIC -w";

}  // namespace

std::filesystem::path threefold_source_dir() {
  if (const char* dir = std::getenv("THREEFOLD_SOURCE_DIR")) return dir;
  return THREEFOLD_DEFAULT_SOURCE_DIR;
}

uint64_t kernel_sources_hash(uint64_t seed) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(threefold_source_dir() / "kernels"))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  uint64_t hash = seed;
  for (const auto& file : files) hash = fnv1a(file.string() + read_text(file), hash);
  return hash;
}

std::filesystem::path threefold_cache_dir() {
  if (const char* dir = std::getenv("THREEFOLD_CACHE_DIR")) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"))
    return std::filesystem::path(xdg) / "threefold";
  if (const char* home = std::getenv("HOME"))
    return std::filesystem::path(home) / ".cache" / "threefold";
  return std::filesystem::temp_directory_path() / "threefold-cache";
}

std::shared_ptr<GoldenLibrary> GoldenLibrary::load(const std::string& design,
                                                   const KernelDefines& defines) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<GoldenLibrary>> loaded;
  const std::lock_guard lock(mutex);

  const auto root = threefold_source_dir();
  const auto entry = root / "host" / "golden" / "entries" / (design + "_entry.cpp");
  std::string command_defines;
  for (const auto& [name, value] : defines) command_defines += fmt::format(" -D{}={}", name, value);
  const uint64_t hash = kernel_sources_hash(
      fnv1a(read_text(entry), fnv1a(std::string(compiler) + compile_flags + command_defines)));
  const std::string key = fmt::format("golden-{}-{:016x}", design, hash);
  if (auto existing = loaded[key].lock()) return existing;

  const auto dir = threefold_cache_dir() / "golden";
  std::filesystem::create_directories(dir);
  const auto library = dir / (key + ".so");
  const bool cached = std::filesystem::exists(library);
  if (!cached) {
    // Compile to a private name, then rename: concurrent runs never load a half-written file.
    const auto temporary = dir / fmt::format("{}.{}.tmp.so", key, getpid());
    const auto log = dir / fmt::format("{}.{}.log", key, getpid());
    const std::string command =
        fmt::format("{} {} -I'{}' -I'{}'{} '{}' -o '{}' > '{}' 2>&1", compiler, compile_flags,
                    (root / "kernels").string(), (root / "host").string(), command_defines,
                    entry.string(), temporary.string(), log.string());
    if (std::system(command.c_str()) != 0) {
      const std::string messages = read_text(log);
      std::filesystem::remove(log);
      throw std::runtime_error(
          fmt::format("golden build of {} failed:\n{}\n{}", design, command, messages));
    }
    std::filesystem::remove(log);
    std::filesystem::rename(temporary, library);
  }
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle)
    throw std::runtime_error(fmt::format("{}: cannot load: {}", library.string(), dlerror()));
  std::shared_ptr<GoldenLibrary> result(new GoldenLibrary(library, handle, cached));
  loaded[key] = result;
  return result;
}

GoldenLibrary::~GoldenLibrary() {
  if (handle_) dlclose(handle_);
}

void* GoldenLibrary::symbol(const char* name) const {
  void* address = dlsym(handle_, name);
  if (!address) throw std::runtime_error(fmt::format("{}: no symbol {}", path_.string(), name));
  return address;
}

}  // namespace threefold
