#pragma once
// Errors in input files, always naming the file, the place in it and what is wrong.
#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace threefold {

enum class BadRecordKind : uint8_t {
  truncated_record,
  bad_header,
  unknown_event_type,
  outside_sensor,
  time_backwards,
  wrong_column_count,
  bad_value,
};
inline constexpr size_t bad_record_kind_count = 7;
std::string_view bad_record_kind_name(BadRecordKind kind);

// Where in a file something is: a byte offset for binary formats, a line number for text.
struct FileLocation {
  enum class Unit : uint8_t { byte, line, none } unit = Unit::none;
  uint64_t value = 0;
  static FileLocation byte(uint64_t offset) { return {Unit::byte, offset}; }
  static FileLocation line(uint64_t number) { return {Unit::line, number}; }
};

std::string format_location(const std::filesystem::path& path, FileLocation where);

class StreamError : public std::runtime_error {
 public:
  StreamError(std::filesystem::path path, FileLocation where, BadRecordKind kind,
              const std::string& reason);
  const std::filesystem::path& path() const { return path_; }
  FileLocation where() const { return where_; }
  BadRecordKind kind() const { return kind_; }

 private:
  std::filesystem::path path_;
  FileLocation where_;
  BadRecordKind kind_;
};

// What --skip-bad skipped: counted per kind, with the first few messages kept for the report.
class BadRecordLog {
 public:
  static constexpr size_t kept_messages = 5;
  void record(const StreamError& error);
  uint64_t total() const;
  uint64_t count(BadRecordKind kind) const { return counts_[static_cast<size_t>(kind)]; }
  const std::vector<std::string>& first_messages() const { return first_messages_; }
  // One line per kind with a non-zero count, e.g. "  3 time_backwards (first: ...)".
  std::string summary() const;

 private:
  std::array<uint64_t, bad_record_kind_count> counts_{};
  std::vector<std::string> first_messages_;
};

}  // namespace threefold
