#include "golden/golden_library.hpp"

#include <fmt/format.h>

#include <fstream>

#include "support/content_hash.hpp"
#include "support/source_paths.hpp"

namespace threefold {
namespace {

constexpr const char* compiler = "g++";
constexpr const char* compile_flags = "-std=c++20 -O3 -shared -fPIC -Wl,-Bsymbolic -w";

// The translation unit: the kernel file inside a namespace, then the entry points.
std::string entry_source(const PortableProgram& program) {
  std::string text =
      fmt::format("#include \"hls/golden_runtime.hpp\"\nnamespace kernel {{\n#include \"{}\"\n}}\n",
                  program.file.generic_string());
  for (const std::string& kernel : program.kernels)
    text += fmt::format("THREEFOLD_GOLDEN_LAUNCH({})\n", kernel);
  return text + "THREEFOLD_GOLDEN_CHANNEL_REPORT()\n";
}

}  // namespace

std::shared_ptr<SharedObject> load_golden_library(const PortableProgram& program) {
  const auto root = threefold_source_dir();
  std::string command_defines;
  for (const auto& [name, value] : program.defines)
    command_defines += fmt::format(" -D{}={}", name, value);
  const std::string source = entry_source(program);
  const uint64_t hash = kernel_sources_hash(
      content_hash(source, content_hash(std::string(compiler) + compile_flags + command_defines)));
  const std::string stem_name = program.file.stem().string();
  return SharedObject::load_or_build(
      "golden", fmt::format("golden-{}-{:016x}", stem_name, hash),
      [&](const std::filesystem::path& stem) {
        const std::string cpp = stem.string() + ".cpp";
        std::ofstream(cpp) << source;
        run_build_command(
            fmt::format("golden build of {}", program.file.string()),
            fmt::format("{} {} -I'{}' -I'{}'{} '{}' -o '{}.so'", compiler, compile_flags,
                        (root / "kernels").string(), (root / "host").string(), command_defines, cpp,
                        stem.string()),
            stem.string() + ".log");
      });
}

}  // namespace threefold
