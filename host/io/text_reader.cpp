#include "io/text_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

namespace threefold {
namespace {

constexpr size_t max_line_bytes = size_t{1} << 16;
constexpr size_t polarity_sniff_bytes = size_t{1} << 16;
constexpr size_t max_columns = 6;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

using Fields = std::array<std::string_view, max_columns + 1>;

// Splits a line into at most max_columns + 1 fields (one more than allowed means "too many").
size_t split(std::string_view line, bool csv, Fields& fields) {
  size_t count = 0;
  if (csv) {
    while (count <= max_columns) {
      const size_t comma = line.find(',');
      fields[count++] = trim(line.substr(0, comma));
      if (comma == std::string_view::npos) break;
      line.remove_prefix(comma + 1);
    }
    return count;
  }
  size_t i = 0;
  while (count <= max_columns) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) break;
    size_t j = i;
    while (j < line.size() && !is_space(line[j])) ++j;
    fields[count++] = line.substr(i, j - i);
    i = j;
  }
  return count;
}

bool looks_numeric(std::string_view field) {
  return !field.empty() && (std::isdigit(static_cast<unsigned char>(field[0])) || field[0] == '-' ||
                            field[0] == '+' || field[0] == '.');
}

template <typename T>
bool parse_number(std::string_view field, T& value) {
  if (!field.empty() && field[0] == '+') field.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  return ec == std::errc() && ptr == field.data() + field.size();
}

double unit_to_us(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::seconds:
      return 1e6;
    case TimeUnit::milliseconds:
      return 1e3;
    case TimeUnit::microseconds:
      return 1.0;
    case TimeUnit::nanoseconds:
      return 1e-3;
  }
  return 1.0;
}

class TextReader final : public EventReader {
 public:
  TextReader(ByteSource source, const PercentHeader& percent, StreamFormat format,
             const ReadOptions& options)
      : EventReader(std::move(source), options), csv_(format == StreamFormat::csv) {
    header_.format = format;
    adopt_geometry(percent);
    line_number_ = percent.lines.size();
    max_x_ = header_.width ? *header_.width : std::numeric_limits<int64_t>::max();
    max_y_ = header_.height ? *header_.height : std::numeric_limits<int64_t>::max();
    if (csv_) column_ = {3, 0, 1, 2};  // x,y,p,t unless a header line names them otherwise
    columns_ = sniff_columns_and_polarity();
    header_.has_camera_column = !csv_ && columns_ >= 5;
    header_.has_ground_truth = !csv_ && columns_ >= 6;
  }

  bool read(EventChunk& chunk, size_t max_events) override {
    chunk.clear();
    chunk.events.reserve(max_events);
    std::string_view line;
    while (chunk.events.size() < max_events && next_line(line)) parse_line(line, chunk);
    return !chunk.events.empty();
  }

 private:
  // Reads the first lines (without consuming them) to learn the column count and the polarity
  // encoding, so one pass can then parse the whole file.
  size_t sniff_columns_and_polarity() {
    auto bytes = source_.peek(polarity_sniff_bytes);
    std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    size_t columns = 0;
    bool saw_minus_one = false, first_line = true;
    Fields fields;
    for (uint64_t line_number = line_number_ + 1; !text.empty(); ++line_number) {
      const size_t end = std::min(text.find('\n'), text.size());
      const bool cut_by_window = end == text.size() && bytes.size() >= polarity_sniff_bytes;
      std::string_view line = text.substr(0, end);
      text.remove_prefix(std::min(end + 1, text.size()));
      if (skippable(line) || cut_by_window) continue;
      const size_t count = split(line, csv_, fields);
      if (first_line && count > 0 && !looks_numeric(fields[0]))
        adopt_column_names(fields, count, line_number);
      first_line = false;
      if (count < 4 || !looks_numeric(fields[0])) continue;
      if (columns == 0) columns = count;
      const std::string_view p = fields[column_[3]];
      saw_minus_one |= p == "-1";
    }
    if (options_.polarity == PolarityEncoding::automatic) {
      minus_plus_ = saw_minus_one;
      header_.detail =
          fmt::format("polarity {} (from the first lines)", minus_plus_ ? "-1/+1" : "0/1");
    } else {
      minus_plus_ = options_.polarity == PolarityEncoding::minus_plus;
    }
    return columns;
  }

  // A first line of column names says where t, x, y and p are: a CSV file may order them as it
  // likes; a text file's camera and ground-truth columns stay fifth and sixth. Names we do not
  // know are an error rather than a guess.
  void adopt_column_names(const Fields& fields, size_t count, uint64_t line_number) {
    auto meaning_of = [](std::string name) -> int {
      std::transform(name.begin(), name.end(), name.begin(),
                     [](unsigned char c) { return char(std::tolower(c)); });
      for (std::string_view t : {"t", "ts", "time", "timestamp", "t_us", "time_us", "timestamp_us"})
        if (name == t) return 0;
      if (name == "x") return 1;
      if (name == "y") return 2;
      for (std::string_view p : {"p", "pol", "polarity"})
        if (name == p) return 3;
      for (std::string_view c : {"c", "cam", "camera", "camera_id"})
        if (name == c) return 4;
      for (std::string_view g : {"gt", "d", "disparity", "ground_truth"})
        if (name == g) return 5;
      return -1;
    };
    std::string names;
    for (size_t i = 0; i < count; ++i) {
      if (i > 0) names.push_back(csv_ ? ',' : ' ');
      names.append(fields[i]);
    }
    const std::string expected =
        csv_ ? "x, y, p and t in any order (t also as ts, time or timestamp; p as pol or polarity)"
             : "t, x, y and p in any order, then camera and ground truth";
    std::array<int, 4> column{-1, -1, -1, -1};
    bool ok = count >= 4 && count <= (csv_ ? 4 : max_columns);
    for (size_t i = 0; ok && i < count; ++i) {
      const int m = meaning_of(std::string(fields[i]));
      if (i < 4 && m >= 0 && m < 4 && column[size_t(m)] < 0)
        column[size_t(m)] = int(i);
      else if (i >= 4 && m == int(i))
        continue;
      else
        ok = false;
    }
    if (!ok)
      throw StreamError(path(), FileLocation::line(line_number), BadRecordKind::bad_value,
                        fmt::format("column names '{}': expected {}", names, expected));
    for (size_t m = 0; m < 4; ++m) column_[m] = size_t(column[m]);
  }

  static bool skippable(std::string_view line) {
    size_t i = 0;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    return i == line.size() || line[i] == '#' || line[i] == '%';
  }

  bool next_line(std::string_view& line) {
    while (true) {
      auto bytes = source_.available();
      if (bytes.empty()) return false;
      auto text = std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      size_t end = text.find('\n');
      if (end == std::string_view::npos) {
        bytes = source_.peek(bytes.size() + max_line_bytes);
        text = std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
        end = text.find('\n');
        if (end == std::string_view::npos && text.size() > max_line_bytes) {
          throw StreamError(
              path(), FileLocation::line(line_number_ + 1), BadRecordKind::bad_value,
              fmt::format("line longer than {} bytes: not a text event file", max_line_bytes));
        }
        if (end == std::string_view::npos) end = text.size();  // last line without newline
      }
      line_storage_.assign(text.substr(0, end));
      source_.consume(std::min(end + 1, text.size()));
      ++line_number_;
      if (skippable(line_storage_)) continue;
      line = line_storage_;
      return true;
    }
  }

  void parse_line(std::string_view line, EventChunk& chunk) {
    Fields f;
    const size_t count = split(line, csv_, f);
    const auto where = FileLocation::line(line_number_);
    const bool first_data_line = !seen_data_line_;
    seen_data_line_ = true;
    if (first_data_line && count > 0 && !looks_numeric(f[0])) return;  // a column-name header
    const size_t expected = columns_ == 0 ? count : columns_;
    const bool count_ok = csv_ ? count == 4 : (count >= 4 && count <= 6);
    if (!count_ok || count != expected) {
      const std::string wanted =
          csv_ ? "4 (x,y,p,t)"
          : columns_ != 0
              ? fmt::format("{} like the lines before (t x y p [camera [gt]])", columns_)
              : std::string("4 to 6 (t x y p [camera [gt]])");
      bad_record(where, BadRecordKind::wrong_column_count,
                 fmt::format("{} columns, expected {}", count, wanted));
      return;
    }
    const std::string_view t_field = f[column_[0]];
    const std::string_view x_field = f[column_[1]];
    const std::string_view y_field = f[column_[2]];
    const std::string_view p_field = f[column_[3]];

    int64_t t = 0;
    bool rounded = false;
    if (!parse_time(t_field, t, rounded)) {
      bad_record(where, BadRecordKind::bad_value,
                 fmt::format("timestamp '{}' is not a number", t_field));
      return;
    }
    int64_t x = 0, y = 0, p = 0;
    if (!parse_number(x_field, x) || !parse_number(y_field, y) || !parse_number(p_field, p)) {
      bad_record(where, BadRecordKind::bad_value,
                 fmt::format("x, y, p '{} {} {}' are not integers", x_field, y_field, p_field));
      return;
    }
    if (options_.one_based) {
      --x;
      --y;
    }
    if (x < 0 || y < 0 || x >= max_x_ || y >= max_y_) {
      bad_record(where, BadRecordKind::outside_sensor,
                 fmt::format("event at ({}, {}){} outside the {}", x, y,
                             options_.one_based ? " (0-based)" : "",
                             header_.width ? fmt::format("{}x{} sensor", max_x_, max_y_)
                                           : std::string("range of 16-bit coordinates")));
      return;
    }
    if (x > 0xFFFF || y > 0xFFFF) {
      bad_record(where, BadRecordKind::outside_sensor, "coordinates beyond 65535");
      return;
    }
    int8_t polarity;
    if (!decode_polarity(p, polarity)) {
      bad_record(
          where, BadRecordKind::bad_value,
          fmt::format("polarity {} (the file uses {} encoding)", p, minus_plus_ ? "-1/+1" : "0/1"));
      return;
    }
    Camera camera = Camera::left;
    if (count >= 5) {
      int64_t id = 0;
      if (!parse_number(f[4], id) || !camera_of(id, camera)) {
        bad_record(
            where, BadRecordKind::bad_value,
            fmt::format("camera id '{}' (left is {}, right is {})", f[4], options_.left_camera_id,
                        right_id_ ? std::to_string(*right_id_) : "the other one"));
        return;
      }
    }
    float ground_truth = 0;
    if (count == 6 && !parse_number(f[5], ground_truth)) {
      bad_record(where, BadRecordKind::bad_value,
                 fmt::format("ground truth '{}' is not a number", f[5]));
      return;
    }
    int64_t& last = last_t_[static_cast<size_t>(camera)];
    if (t < last) {
      bad_record(
          where, BadRecordKind::time_backwards,
          fmt::format("timestamp {} us after {} us{}", t, last,
                      count >= 5 ? fmt::format(" on the {} camera", camera_name(camera)) : ""));
      return;
    }
    last = t;
    if (rounded && rounded_time_events_++ == 0)
      first_rounded_time_ = fmt::format("line {}: '{}'", line_number_, t_field);
    chunk.events.push_back(
        Event{t, static_cast<uint16_t>(x), static_cast<uint16_t>(y), polarity, camera});
    if (count == 6) chunk.ground_truth.push_back(ground_truth);
  }

  // `rounded`: the time had a fraction of a microsecond.
  bool parse_time(std::string_view field, int64_t& t, bool& rounded) const {
    const bool integral = field.find_first_of(".eE") == std::string_view::npos;
    if (integral && options_.time_unit == TimeUnit::microseconds) return parse_number(field, t);
    double value = 0;
    if (!parse_number(field, value) || !std::isfinite(value)) return false;
    const double us = value * unit_to_us(options_.time_unit);
    t = static_cast<int64_t>(std::llround(us));
    rounded =
        std::abs(us - double(t)) > std::max(1e-6, std::abs(us) * 1e-12);  // beyond float error
    return true;
  }

  bool decode_polarity(int64_t p, int8_t& polarity) const {
    if (minus_plus_) {
      if (p != -1 && p != 1) return false;
      polarity = static_cast<int8_t>(p);
    } else {
      if (p != 0 && p != 1) return false;
      polarity = p == 1 ? 1 : -1;
    }
    return true;
  }

  bool camera_of(int64_t id, Camera& camera) {
    if (id == options_.left_camera_id) {
      camera = Camera::left;
      return true;
    }
    if (!right_id_) right_id_ = id;
    if (id != *right_id_) return false;
    camera = Camera::right;
    return true;
  }

  bool csv_;
  std::array<size_t, 4> column_{0, 1, 2, 3};  // the fields of t, x, y, p
  size_t columns_ = 0;
  bool minus_plus_ = false;
  bool seen_data_line_ = false;
  uint64_t line_number_ = 0;
  std::string line_storage_;
  int64_t max_x_ = 0, max_y_ = 0;
  std::optional<int64_t> right_id_;
  std::array<int64_t, 2> last_t_{std::numeric_limits<int64_t>::min(),
                                 std::numeric_limits<int64_t>::min()};
};

}  // namespace

std::unique_ptr<EventReader> make_text_reader(ByteSource source, const PercentHeader& header,
                                              StreamFormat format, const ReadOptions& options) {
  return std::make_unique<TextReader>(std::move(source), header, format, options);
}

}  // namespace threefold
