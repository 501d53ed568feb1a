#include "io/percent_header.hpp"

#include <algorithm>
#include <charconv>
#include <string_view>

namespace threefold {
namespace {

constexpr size_t max_header_line_bytes = 4096;

std::string trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\r' || text.back() == '\t'))
    text.remove_suffix(1);
  return std::string(text);
}

std::optional<int> to_int(std::string_view text) {
  int value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr == text.data()) return std::nullopt;
  return value;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

void interpret(PercentHeader& header, const std::string& line) {
  const std::string lowered = lower(line);
  auto value_after = [&](std::string_view key) -> std::optional<std::string> {
    if (lowered.rfind(key, 0) != 0) return std::nullopt;
    return trim(std::string_view(line).substr(key.size()));
  };
  if (auto v = value_after("width ")) header.width = to_int(*v);
  if (auto v = value_after("height ")) header.height = to_int(*v);
  if (value_after("version ")) header.is_dat = true;
  if (lowered.rfind("data file containing", 0) == 0) header.is_dat = true;
  if (lowered.rfind("produced by cephis", 0) == 0) header.is_legacy_dat = true;
  if (auto v = value_after("layout ")) header.layout = lower(*v);
  if (auto v = value_after("evt ")) {
    header.evt_version_major = to_int(*v);
    if (auto dot = v->find('.'); dot != std::string::npos)
      header.evt_version_minor = to_int(std::string_view(*v).substr(dot + 1));
  }
  if (auto v = value_after("geometry ")) {  // "% geometry 1280x720"
    if (auto x = v->find('x'); x != std::string::npos) {
      header.width = to_int(std::string_view(*v).substr(0, x));
      header.height = to_int(std::string_view(*v).substr(x + 1));
    }
  }
  if (auto v = value_after("format ")) {  // "% format EVT3;height=720;width=1280"
    const std::string f = lower(*v);
    if (f.rfind("evt3", 0) == 0) header.evt_version_major = 3;
    if (f.rfind("evt2", 0) == 0) header.evt_version_major = 2;
    if (f.rfind("evt21", 0) == 0) header.evt_version_minor = 1;
    for (std::string_view key : {"width=", "height="}) {
      if (auto at = f.find(key); at != std::string::npos) {
        auto value = to_int(std::string_view(f).substr(at + key.size()));
        (key == "width=" ? header.width : header.height) = value;
      }
    }
  }
}

}  // namespace

PercentHeader read_percent_header(ByteSource& source) {
  PercentHeader header;
  while (true) {
    auto bytes = source.peek(max_header_line_bytes);
    if (bytes.empty() || bytes[0] != '%') break;
    const auto newline = std::find(bytes.begin(), bytes.end(), uint8_t{'\n'});
    if (newline == bytes.end()) {
      header.complete = false;
      break;
    }
    const size_t length = static_cast<size_t>(newline - bytes.begin());
    std::string line =
        trim(std::string_view(reinterpret_cast<const char*>(bytes.data()) + 1, length - 1));
    source.consume(length + 1);
    header.size_bytes += length + 1;
    if (lower(line) == "end") break;  // newer RAW files close the header with "% end"
    interpret(header, line);
    header.lines.push_back(std::move(line));
  }
  return header;
}

}  // namespace threefold
