#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace threefold {

enum class StreamFormat { dat_cd, dat_legacy, evt2, evt3, text, csv };

std::string_view stream_format_name(StreamFormat format);
// Parses the names --to and --format accept: dat, dat-cd, dat-legacy, evt2, evt3, text, csv.
std::optional<StreamFormat> parse_stream_format(std::string_view name);

// What a reader learned about the stream before (and while) reading it.
struct StreamHeader {
  StreamFormat format = StreamFormat::text;
  std::optional<int> width;  // from the header or the user, if known
  std::optional<int> height;
  std::string geometry_source;  // "header", "option", or empty when unknown
  bool has_camera_column = false;
  bool has_ground_truth = false;
  std::string detail;  // e.g. how a DAT layout was decided
};

}  // namespace threefold
