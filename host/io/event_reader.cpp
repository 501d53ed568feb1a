#include "io/event_reader.hpp"

#include <fmt/format.h>

namespace threefold {

void EventReader::bad_record(FileLocation where, BadRecordKind kind, const std::string& reason) {
  StreamError error(source_.path(), where, kind, reason);
  if (!options_.skip_bad) throw error;
  bad_records_.record(error);
}

void EventReader::adopt_geometry(const PercentHeader& percent) {
  header_.width = percent.width;
  header_.height = percent.height;
  if (percent.width && percent.height) header_.geometry_source = "header";
  if (options_.width && options_.height) {
    header_.width = options_.width;
    header_.height = options_.height;
    header_.geometry_source = "option";
  }
  limit_x_ = header_.width ? static_cast<uint32_t>(*header_.width) : ~0u;
  limit_y_ = header_.height ? static_cast<uint32_t>(*header_.height) : ~0u;
}

std::span<const uint8_t> EventReader::whole_units(size_t unit_bytes, const char* unit_name) {
  auto bytes = source_.peek(unit_bytes);
  if (bytes.size() >= unit_bytes || bytes.empty()) return bytes;
  const uint64_t at = source_.offset();
  const size_t got = bytes.size();
  source_.consume(got);
  bad_record(FileLocation::byte(at), BadRecordKind::truncated_record,
             fmt::format("truncated {}: {} of {} bytes", unit_name, got, unit_bytes));
  return {};
}

}  // namespace threefold
