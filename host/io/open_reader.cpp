#include "io/open_reader.hpp"

#include <algorithm>

#include "io/binary_readers.hpp"
#include "io/percent_header.hpp"
#include "io/text_reader.hpp"

namespace threefold {
namespace {

constexpr size_t sniff_bytes = 4096;

std::string fmt_unsupported_evt(int major, int minor) {
  return "EVT " + std::to_string(major) + "." + std::to_string(minor) +
         " is not supported (threefold reads EVT 2.0 and EVT 3.0)";
}

bool is_text(std::span<const uint8_t> bytes) {
  return std::all_of(bytes.begin(), bytes.end(), [](uint8_t c) {
    return c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7F);
  });
}

// CSV when the first data line has commas.
StreamFormat text_kind(std::span<const uint8_t> bytes) {
  std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  while (!text.empty()) {
    const size_t end = std::min(text.find('\n'), text.size());
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(std::min(end + 1, text.size()));
    if (line.empty() || line[0] == '#' || line[0] == '%') continue;
    return line.find(',') != std::string_view::npos ? StreamFormat::csv : StreamFormat::text;
  }
  return StreamFormat::text;
}

std::unique_ptr<EventReader> make(StreamFormat format, ByteSource source,
                                  const PercentHeader& header, ReadOptions options) {
  switch (format) {
    case StreamFormat::dat_cd:
    case StreamFormat::dat_legacy:
      // "--format dat-legacy" pins the layout; plain "dat" still decides from header and records.
      if (format == StreamFormat::dat_legacy && options.dat_layout == DatLayoutChoice::automatic)
        options.dat_layout = DatLayoutChoice::legacy;
      return make_dat_reader(std::move(source), header, options);
    case StreamFormat::evt2:
      return make_evt2_reader(std::move(source), header, options);
    case StreamFormat::evt3:
      return make_evt3_reader(std::move(source), header, options);
    case StreamFormat::text:
    case StreamFormat::csv:
      return make_text_reader(std::move(source), header, format, options);
  }
  return nullptr;
}

}  // namespace

std::unique_ptr<EventReader> open_reader(const std::filesystem::path& path,
                                         const ReadOptions& options,
                                         std::optional<StreamFormat> forced_format) {
  return open_reader(ByteSource(path), options, forced_format);
}

std::unique_ptr<EventReader> open_reader(ByteSource source, const ReadOptions& options,
                                         std::optional<StreamFormat> forced_format) {
  if (!forced_format) forced_format = options.format;
  if (source.peek(1).empty()) {
    throw StreamError(source.path(), FileLocation::byte(0), BadRecordKind::bad_header,
                      "empty file");
  }
  if (const auto magic = source.peek(12);
      std::string_view(reinterpret_cast<const char*>(magic.data()), magic.size()) ==
      "#!AER-DAT4.0") {
    throw StreamError(source.path(), FileLocation::byte(0), BadRecordKind::bad_header,
                      "AEDAT 4 files are not supported yet (convert them to DAT or text first)");
  }
  PercentHeader header;
  if (source.peek(1)[0] == '%') {
    header = read_percent_header(source);
    if (!header.complete) {
      throw StreamError(source.path(), FileLocation::byte(header.size_bytes),
                        BadRecordKind::bad_header,
                        "header line without a newline: truncated or garbage header");
    }
  }
  if (forced_format) return make(*forced_format, std::move(source), header, options);

  if (header.evt_version_major) {
    const int major = *header.evt_version_major;
    const int minor = header.evt_version_minor.value_or(0);
    if (major == 2 && minor == 0) return make_evt2_reader(std::move(source), header, options);
    if (major == 3) return make_evt3_reader(std::move(source), header, options);
    throw StreamError(source.path(), FileLocation::byte(0), BadRecordKind::bad_header,
                      fmt_unsupported_evt(major, minor));
  }
  if (header.is_dat || header.is_legacy_dat || header.layout) {
    return make_dat_reader(std::move(source), header, options);
  }
  const auto rest = source.peek(sniff_bytes);
  if (!rest.empty() && is_text(rest)) {
    return make_text_reader(std::move(source), header, text_kind(rest), options);
  }
  if (!header.lines.empty() && rest.size() >= 2 && rest[0] == 0x00 && rest[1] == 0x08) {
    return make_dat_reader(std::move(source), header, options);  // an unlabelled DAT header
  }
  if (!header.lines.empty()) {
    throw StreamError(source.path(), FileLocation::byte(0), BadRecordKind::bad_header,
                      "the '%' header names no known format (expected '% evt 2.0', '% evt 3.0' "
                      "or a DAT header such as '% Version 2')");
  }
  if (rest.empty()) {
    throw StreamError(source.path(), FileLocation::byte(header.size_bytes),
                      BadRecordKind::bad_header, "header only, no events");
  }
  throw StreamError(source.path(), FileLocation::byte(0), BadRecordKind::bad_header,
                    "binary data without a '%' header: not a DAT or RAW file (they start with "
                    "one), nor text; pass --format to force a reader");
}

}  // namespace threefold
