#pragma once
// The widening step of the bounded timelines (cycle/activity_timeline.hpp,
// model_cycle/throughput_timeline.hpp): bins 2i and 2i + 1 become bin i, counts summed, so the
// bin width doubles and no count is lost.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace threefold::model {

template <size_t N>
void merge_bin_pairs(std::vector<std::array<uint64_t, N>>& bins) {
  for (size_t i = 0; i < bins.size(); i += 2) {
    std::array<uint64_t, N> merged = bins[i];
    if (i + 1 < bins.size())
      for (size_t c = 0; c < N; ++c) merged[c] += bins[i + 1][c];
    bins[i / 2] = merged;
  }
  bins.resize((bins.size() + 1) / 2);
}

}  // namespace threefold::model
