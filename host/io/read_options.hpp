#pragma once
// Everything a user can tell the readers about a file that the file does not say itself.
#include <cstdint>
#include <optional>

#include "io/stream_format.hpp"

namespace threefold {

enum class DatLayoutChoice { automatic, cd, legacy };
enum class PolarityEncoding { automatic, zero_one, minus_plus };
enum class TimeUnit { seconds, milliseconds, microseconds, nanoseconds };

struct ReadOptions {
  bool skip_bad = false;  // skip, count and report bad records instead of stopping
  std::optional<StreamFormat> format;  // force a reader instead of sniffing the content
  std::optional<int> width;
  std::optional<int> height;
  DatLayoutChoice dat_layout = DatLayoutChoice::automatic;
  // Text and CSV.
  TimeUnit time_unit = TimeUnit::microseconds;
  bool one_based = false;
  PolarityEncoding polarity = PolarityEncoding::automatic;
  int left_camera_id = 0;
  // EVT 3.0: sensors step TIME_LOW back by a few microseconds inside one TIME_HIGH period. Such
  // steps up to this bound are not wraps; their events keep the stream's newest time (counted).
  int64_t evt3_backstep_tolerance_us = 64;
};

}  // namespace threefold
