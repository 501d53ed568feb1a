#pragma once
// The one way threefold reads a whole file into memory.
#include <filesystem>
#include <string>

namespace threefold {

// The file's bytes; std::runtime_error "PATH: cannot read: REASON" when it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace threefold
