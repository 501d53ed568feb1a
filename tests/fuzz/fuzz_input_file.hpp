#pragma once
// The fuzzed bytes as a file, for readers that take a path: one file per process, rewritten for
// each input (libFuzzer runs one input at a time per process).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace threefold::fuzz {

// The process's scratch folder, removed when the fuzzer exits normally.
struct ScratchFolder {
  std::filesystem::path path;
  ScratchFolder()
      : path(std::filesystem::temp_directory_path() /
             ("threefold-fuzz-" + std::to_string(getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

inline std::filesystem::path input_file(const uint8_t* data, size_t size, const std::string& name) {
  static const ScratchFolder folder;
  const auto path = folder.path / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

}  // namespace threefold::fuzz
