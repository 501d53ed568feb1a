#include "golden/golden_library.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "support/content_hash.hpp"
#include "support/run_process.hpp"
#include "support/source_paths.hpp"

namespace threefold {
namespace {

constexpr const char* compiler = "g++";
// One string, as the cache key hashes it; split at spaces into arguments. A sanitizer build of
// threefold builds the kernel libraries with its sanitizers, so they check the kernels too.
// -fno-gnu-unique: g++ makes an inline function's statics (the channel registry) unique across
// the whole process, so a second kernel library loaded beside the first would report (and after
// the first is unloaded, read) the first's channels: AddressSanitizer found it.
constexpr const char* compile_flags =
    "-std=c++20 -O3 -shared -fPIC -Wl,-Bsymbolic -fno-gnu-unique "
    "-w " THREEFOLD_GOLDEN_SANITIZE_FLAGS;

std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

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
        std::vector<std::string> argv{compiler};
        for (std::string& flag : split_words(compile_flags)) argv.push_back(std::move(flag));
        argv.push_back("-I" + (root / "kernels").string());
        argv.push_back("-I" + (root / "host").string());
        for (const auto& [name, value] : program.defines)
          argv.push_back(fmt::format("-D{}={}", name, value));
        argv.insert(argv.end(), {cpp, "-o", stem.string() + ".so"});
        run_tool(fmt::format("golden build of {}", program.file.string()), argv);
      });
}

}  // namespace threefold
