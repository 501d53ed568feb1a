#include "support/content_hash.hpp"

#include <algorithm>
#include <vector>

#include "support/source_paths.hpp"
#include "support/text_file.hpp"

namespace threefold {

uint64_t folder_contents_hash(const std::filesystem::path& folder, uint64_t seed) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  uint64_t hash = seed;
  for (const auto& file : files) hash = content_hash(file.string() + read_text_file(file), hash);
  return hash;
}

uint64_t kernel_sources_hash(uint64_t seed) {
  return folder_contents_hash(threefold_source_dir() / "kernels", seed);
}

}  // namespace threefold
