#pragma once
// The `%`-prefixed text header that Prophesee DAT and RAW files (and some CSVs) start with.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/byte_source.hpp"

namespace threefold {

struct PercentHeader {
  std::vector<std::string> lines;  // without the leading '%' and trailing newline
  uint64_t size_bytes = 0;
  std::optional<int> width;
  std::optional<int> height;
  std::optional<int> evt_version_major;  // 2 or 3, from "% evt 2.0" or "% format EVT3;..."
  std::optional<int> evt_version_minor;
  bool is_dat = false;                // "% Version N" or "% Data file containing ..."
  bool is_legacy_dat = false;         // "% produced by Cephis" (the seed's DVSSimulator)
  std::optional<std::string> layout;  // threefold's "% Layout legacy" / "% Layout cd"
  bool complete = true;               // false when a header line has no newline (truncated)
};

// Reads the header lines at the current position and consumes them.
PercentHeader read_percent_header(ByteSource& source);

}  // namespace threefold
