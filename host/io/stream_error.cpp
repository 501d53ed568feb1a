#include "io/stream_error.hpp"

#include <fmt/format.h>

namespace threefold {

std::string_view bad_record_kind_name(BadRecordKind kind) {
  switch (kind) {
    case BadRecordKind::truncated_record:
      return "truncated record";
    case BadRecordKind::bad_header:
      return "bad header";
    case BadRecordKind::unknown_event_type:
      return "unknown event type";
    case BadRecordKind::outside_sensor:
      return "coordinates outside the sensor";
    case BadRecordKind::time_backwards:
      return "timestamp going backwards";
    case BadRecordKind::wrong_column_count:
      return "wrong number of columns";
    case BadRecordKind::bad_value:
      return "bad value";
  }
  return "unknown";
}

std::string format_location(const std::filesystem::path& path, FileLocation where) {
  switch (where.unit) {
    case FileLocation::Unit::byte:
      return fmt::format("{}: byte {}", path.string(), where.value);
    case FileLocation::Unit::line:
      return fmt::format("{}: line {}", path.string(), where.value);
    case FileLocation::Unit::none:
      break;
  }
  return path.string();
}

StreamError::StreamError(std::filesystem::path path, FileLocation where, BadRecordKind kind,
                         const std::string& reason)
    : std::runtime_error(fmt::format("{}: {}", format_location(path, where), reason)),
      path_(std::move(path)),
      where_(where),
      kind_(kind) {}

void BadRecordLog::record(const StreamError& error) {
  ++counts_[static_cast<size_t>(error.kind())];
  if (first_messages_.size() < kept_messages) first_messages_.emplace_back(error.what());
}

uint64_t BadRecordLog::total() const {
  uint64_t sum = 0;
  for (uint64_t c : counts_) sum += c;
  return sum;
}

std::string BadRecordLog::summary() const {
  std::string text;
  for (size_t k = 0; k < bad_record_kind_count; ++k) {
    if (counts_[k] == 0) continue;
    text += fmt::format("  {:>10} {}\n", counts_[k],
                        bad_record_kind_name(static_cast<BadRecordKind>(k)));
  }
  for (const auto& message : first_messages_) text += fmt::format("    e.g. {}\n", message);
  return text;
}

}  // namespace threefold
