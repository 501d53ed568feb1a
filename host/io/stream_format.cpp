#include "io/stream_format.hpp"

namespace threefold {

std::string_view stream_format_name(StreamFormat format) {
  switch (format) {
    case StreamFormat::dat_cd:
      return "Prophesee DAT (CD layout x:14 y:14 p:4)";
    case StreamFormat::dat_legacy:
      return "Prophesee DAT (legacy layout x:9 y:8 p:1)";
    case StreamFormat::evt2:
      return "Prophesee EVT 2.0 RAW";
    case StreamFormat::evt3:
      return "Prophesee EVT 3.0 RAW";
    case StreamFormat::text:
      return "text (t x y p [camera [ground_truth]])";
    case StreamFormat::csv:
      return "CSV (x,y,p,t)";
  }
  return "unknown";
}

std::optional<StreamFormat> parse_stream_format(std::string_view name) {
  if (name == "dat" || name == "dat-cd") return StreamFormat::dat_cd;
  if (name == "dat-legacy") return StreamFormat::dat_legacy;
  if (name == "evt2") return StreamFormat::evt2;
  if (name == "evt3") return StreamFormat::evt3;
  if (name == "text" || name == "txt") return StreamFormat::text;
  if (name == "csv") return StreamFormat::csv;
  return std::nullopt;
}

}  // namespace threefold
