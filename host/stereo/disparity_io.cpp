#include "stereo/disparity_io.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cstring>
#include <fstream>

#include "io/byte_source.hpp"
#include "io/percent_header.hpp"
#include "io/stream_error.hpp"

namespace threefold {
namespace {

constexpr std::string_view magic = "% threefold disparity events v1\n";
constexpr size_t record_bytes = 20;

std::ofstream create(const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot create", path.string()));
  return out;
}

template <typename T>
bool parse(std::string_view field, T& value) {
  auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  return ec == std::errc() && ptr == field.data() + field.size();
}

void append_binary_records(std::span<const DisparityEvent> events, std::vector<char>& buffer) {
  const size_t first = buffer.size();
  buffer.resize(first + events.size() * record_bytes);
  char* p = buffer.data() + first;
  for (const DisparityEvent& e : events) {
    const uint16_t reserved = 0;
    std::memcpy(p, &e.t_us, 8);
    std::memcpy(p + 8, &e.x, 2);
    std::memcpy(p + 10, &e.y, 2);
    std::memcpy(p + 12, &e.disparity, 2);
    std::memcpy(p + 14, &reserved, 2);
    std::memcpy(p + 16, &e.sad, 4);
    p += record_bytes;
  }
}

void append_csv_records(std::span<const DisparityEvent> events, fmt::memory_buffer& text) {
  for (const DisparityEvent& e : events)
    fmt::format_to(std::back_inserter(text), "{},{},{},{},{}\n", e.t_us, e.x, e.y, e.disparity,
                   e.sad);
}

void write_all(std::ofstream& out, const char* data, size_t size,
               const std::filesystem::path& path) {
  out.write(data, static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
}

}  // namespace

DisparityWriter::DisparityWriter(std::filesystem::path binary_path, std::filesystem::path csv_path,
                                 int width, int height)
    : binary_path_(std::move(binary_path)), csv_path_(std::move(csv_path)) {
  if (!binary_path_.empty()) {
    binary_ = create(binary_path_);
    const std::string header = fmt::format(
        "{}% Width {}\n% Height {}\n% record t:i64 x:u16 y:u16 d:u16 0:u16 sad:u32\n% end\n", magic,
        width, height);
    write_all(binary_, header.data(), header.size(), binary_path_);
  }
  if (!csv_path_.empty()) {
    csv_ = create(csv_path_);
    const std::string_view header = "t_us,x,y,disparity,sad\n";
    write_all(csv_, header.data(), header.size(), csv_path_);
  }
}

void DisparityWriter::write(std::span<const DisparityEvent> events) {
  if (binary_.is_open()) {
    binary_buffer_.clear();
    append_binary_records(events, binary_buffer_);
    write_all(binary_, binary_buffer_.data(), binary_buffer_.size(), binary_path_);
  }
  if (csv_.is_open()) {
    csv_buffer_.clear();
    append_csv_records(events, csv_buffer_);
    write_all(csv_, csv_buffer_.data(), csv_buffer_.size(), csv_path_);
  }
  events_ += events.size();
}

void DisparityWriter::close() {
  const auto finish = [](std::ofstream& out, const std::filesystem::path& path) {
    if (!out.is_open()) return;
    out.close();
    if (out.fail()) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
  };
  finish(binary_, binary_path_);
  finish(csv_, csv_path_);
}

void write_disparity_binary(const std::filesystem::path& path,
                            std::span<const DisparityEvent> events, int width, int height) {
  DisparityWriter writer(path, {}, width, height);
  writer.write(events);
  writer.close();
}

void write_disparity_csv(const std::filesystem::path& path,
                         std::span<const DisparityEvent> events) {
  DisparityWriter writer({}, path, 0, 0);
  writer.write(events);
  writer.close();
}

std::optional<std::pair<int, int>> disparity_file_sensor_size(const std::filesystem::path& path) {
  ByteSource source(path);
  const auto head = source.peek(magic.size());
  const std::string_view start(reinterpret_cast<const char*>(head.data()), head.size());
  if (start.substr(0, magic.size()) != magic) return std::nullopt;
  const PercentHeader header = read_percent_header(source);
  if (!header.width || !header.height) return std::nullopt;
  return std::pair{*header.width, *header.height};
}

std::vector<DisparityEvent> read_disparity_events(const std::filesystem::path& path) {
  ByteSource source(path);
  std::vector<DisparityEvent> events;
  const auto head = source.peek(magic.size());
  if (head.empty())
    throw StreamError(path, FileLocation::byte(0), BadRecordKind::bad_header, "empty file");
  const std::string_view start(reinterpret_cast<const char*>(head.data()), head.size());
  if (start.substr(0, magic.size()) == magic) {
    read_percent_header(source);
    while (true) {
      const auto bytes = source.peek(record_bytes);
      if (bytes.empty()) break;
      if (bytes.size() < record_bytes)
        throw StreamError(
            path, FileLocation::byte(source.offset()), BadRecordKind::truncated_record,
            fmt::format("truncated record: {} of {} bytes", bytes.size(), record_bytes));
      const size_t n = bytes.size() / record_bytes;
      for (size_t i = 0; i < n; ++i) {
        const uint8_t* p = bytes.data() + i * record_bytes;
        DisparityEvent e;
        std::memcpy(&e.t_us, p, 8);
        std::memcpy(&e.x, p + 8, 2);
        std::memcpy(&e.y, p + 10, 2);
        std::memcpy(&e.disparity, p + 12, 2);
        std::memcpy(&e.sad, p + 16, 4);
        events.push_back(e);
      }
      source.consume(n * record_bytes);
    }
    return events;
  }
  // CSV: t_us,x,y,disparity,sad with an optional column-name line.
  std::ifstream in(path);
  std::string line;
  uint64_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || (number == 1 && line.rfind("t_us", 0) == 0)) continue;
    std::string_view rest(line);
    std::vector<std::string_view> fields;
    while (fields.size() <= 5) {
      const size_t comma = rest.find(',');
      fields.push_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    DisparityEvent e;
    if (fields.size() != 5)
      throw StreamError(
          path, FileLocation::line(number), BadRecordKind::wrong_column_count,
          fmt::format("{} columns, expected 5 (t_us,x,y,disparity,sad)", fields.size()));
    if (!parse(fields[0], e.t_us) || !parse(fields[1], e.x) || !parse(fields[2], e.y) ||
        !parse(fields[3], e.disparity) || !parse(fields[4], e.sad))
      throw StreamError(path, FileLocation::line(number), BadRecordKind::bad_value,
                        fmt::format("not a disparity event: '{}'", line));
    events.push_back(e);
  }
  return events;
}

}  // namespace threefold
