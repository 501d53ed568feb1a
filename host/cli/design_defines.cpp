#include "cli/design_defines.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <regex>
#include <set>

#include "support/source_paths.hpp"
#include "support/text_file.hpp"

namespace threefold::cli {
namespace {

struct KernelNames {
  std::set<std::string> identifiers;  // every identifier of the files
  std::set<std::string> macros;       // the names they #define or test with #ifndef/#ifdef
};

KernelNames kernel_names() {
  KernelNames names;
  const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  const std::regex macro(R"(#\s*(?:define|ifndef|ifdef)\s+([A-Za-z_][A-Za-z0-9_]*))");
  for (const char* folder : {"kernels/stereo", "kernels/hls"}) {
    const auto dir = threefold_source_dir() / folder;
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const auto ext = entry.path().extension();
      if (ext != ".cl" && ext != ".h") continue;
      const std::string text = read_text_file(entry.path());
      for (std::sregex_iterator it(text.begin(), text.end(), identifier), end; it != end; ++it)
        names.identifiers.insert(it->str());
      for (std::sregex_iterator it(text.begin(), text.end(), macro), end; it != end; ++it)
        names.macros.insert((*it)[1].str());
    }
  }
  return names;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

void warn_unused_design_defines(const std::map<std::string, std::string>& defines) {
  if (defines.empty()) return;
  const KernelNames names = kernel_names();
  if (names.identifiers.empty()) return;  // kernels/ not found: the build will say so
  for (const auto& [name, value] : defines) {
    if (names.identifiers.count(name)) continue;
    std::string closest;
    size_t best = 3;  // suggest only names at most two edits away
    for (const std::string& candidate : names.macros) {
      const size_t d = edit_distance(name, candidate);
      if (d < best) best = d, closest = candidate;
    }
    fmt::print(
        stderr, "warning: -D {}={}: no kernel file of the seed designs uses {}{}\n", name, value,
        name,
        closest.empty() ? ", it changes nothing" : fmt::format(" (did you mean {}?)", closest));
  }
}

}  // namespace threefold::cli
