#pragma once
// What reading one file had to skip or change, kept after its reader is gone so that commands
// that load a whole recording still tell the user.
#include <cstdint>
#include <filesystem>
#include <string>

#include "io/stream_error.hpp"

namespace threefold {

struct ReadSummary {
  std::filesystem::path path;
  BadRecordLog bad_records;          // skipped under --skip-bad
  uint64_t rounded_time_events = 0;  // text times with a fraction of a microsecond
  std::string first_rounded_time;    // "line N: 'text'"
};

}  // namespace threefold
