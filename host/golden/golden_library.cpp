#include "golden/golden_library.hpp"

#include <fmt/format.h>

#include "support/content_hash.hpp"
#include "support/source_paths.hpp"
#include "support/text_file.hpp"

namespace threefold {
namespace {

constexpr const char* compiler = "g++";
constexpr const char* compile_flags = "-std=c++17 -O3 -shared -fPIC -w";

}  // namespace

std::shared_ptr<SharedObject> load_golden_library(const std::string& design,
                                                  const KernelDefines& defines) {
  const auto root = threefold_source_dir();
  const auto entry = root / "host" / "golden" / "entries" / (design + "_entry.cpp");
  std::string command_defines;
  for (const auto& [name, value] : defines) command_defines += fmt::format(" -D{}={}", name, value);
  const uint64_t hash = kernel_sources_hash(content_hash(
      read_text_file(entry), content_hash(std::string(compiler) + compile_flags + command_defines)));
  return SharedObject::load_or_build(
      "golden", fmt::format("golden-{}-{:016x}", design, hash),
      [&](const std::filesystem::path& stem) {
        run_build_command(
            fmt::format("golden build of {}", design),
            fmt::format("{} {} -I'{}' -I'{}'{} '{}' -o '{}.so'", compiler, compile_flags,
                        (root / "kernels").string(), (root / "host").string(), command_defines,
                        entry.string(), stem.string()),
            stem.string() + ".log");
      });
}

}  // namespace threefold
