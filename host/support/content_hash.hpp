#pragma once
// The one hash of threefold's cache keys: 64-bit FNV-1a (stable across runs and machines, unlike
// std::hash), chained by passing the previous hash as the seed.
#include <cstdint>
#include <filesystem>
#include <string_view>

namespace threefold {

inline constexpr uint64_t content_hash_seed = 1469598103934665603ull;

constexpr uint64_t content_hash(std::string_view text, uint64_t seed = content_hash_seed) {
  uint64_t hash = seed;
  for (const char c : text) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return hash;
}

// Chains every file under `folder` (names and contents, in name order) into `seed`.
uint64_t folder_contents_hash(const std::filesystem::path& folder,
                              uint64_t seed = content_hash_seed);

// Chains every file under kernels/ (the kernel files and every header they can include) into
// `seed`, so cache keys go stale with any of them.
uint64_t kernel_sources_hash(uint64_t seed = content_hash_seed);

}  // namespace threefold
