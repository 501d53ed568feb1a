// Prophesee DAT: `%` header, one byte event type, one byte event size, then 8-byte records
// `u32 t_us, u32 data`. CD layout: x = data[13:0], y = data[27:14], p = data[31:28].
// Legacy layout (the seed's DVSSimulator): x = data[8:0], y = data[16:9], p = data[17].
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "io/binary_readers.hpp"

namespace threefold {
namespace {

constexpr size_t record_bytes = 8;
constexpr size_t layout_sample_records = 4096;
constexpr uint8_t cd_event_type = 0x00;

struct Record {
  uint32_t t;
  uint32_t data;
};

inline Record load_record(const uint8_t* p) {
  Record r;
  std::memcpy(&r.t, p, 4);
  std::memcpy(&r.data, p + 4, 4);
  return r;
}

class DatReader final : public EventReader {
 public:
  DatReader(ByteSource source, const PercentHeader& percent, const ReadOptions& options)
      : EventReader(std::move(source), options) {
    adopt_geometry(percent);
    read_type_and_size(percent);
    choose_layout(percent);
  }

  bool read(EventChunk& chunk, size_t max_events) override {
    chunk.clear();
    chunk.events.resize(max_events);
    Event* out = chunk.events.data();
    size_t n = 0;
    while (n < max_events) {
      const auto bytes = whole_units(record_bytes, "record");
      if (bytes.empty()) break;
      const size_t records = std::min(bytes.size() / record_bytes, max_events - n);
      n += legacy_ ? decode<true>(bytes.data(), records, out + n)
                   : decode<false>(bytes.data(), records, out + n);
      source_.consume(records * record_bytes);
    }
    chunk.events.resize(n);
    return n > 0;
  }

 private:
  void read_type_and_size(const PercentHeader& percent) {
    auto bytes = source_.peek(2);
    if (bytes.size() < 2) {
      throw StreamError(path(), FileLocation::byte(source_.offset()),
                        bytes.empty() && percent.lines.empty() ? BadRecordKind::bad_header
                                                               : BadRecordKind::truncated_record,
                        "DAT file ends before its event type and size bytes");
    }
    const uint8_t type = bytes[0];
    const uint8_t size = bytes[1];
    if (type != cd_event_type) {
      throw StreamError(path(), FileLocation::byte(source_.offset()),
                        BadRecordKind::unknown_event_type,
                        fmt::format("DAT event type 0x{:02x} is not CD (0x00)", type));
    }
    if (size != record_bytes) {
      throw StreamError(path(), FileLocation::byte(source_.offset() + 1), BadRecordKind::bad_header,
                        fmt::format("DAT event size {} (expected {})", size, record_bytes));
    }
    source_.consume(2);
  }

  void choose_layout(const PercentHeader& percent) {
    std::string reason;
    bool legacy = false;
    if (options_.dat_layout != DatLayoutChoice::automatic) {
      legacy = options_.dat_layout == DatLayoutChoice::legacy;
      reason = "given by option";
    } else if (percent.layout) {
      legacy = percent.layout->rfind("legacy", 0) == 0;
      reason = fmt::format("header says 'Layout {}'", *percent.layout);
    } else if (percent.is_legacy_dat) {
      legacy = true;
      reason = "header says 'produced by Cephis'";
    } else {
      // Decode a sample both ways; a layout is plausible when every record decodes sensibly.
      auto bytes = source_.peek(layout_sample_records * record_bytes);
      const size_t records = bytes.size() / record_bytes;
      bool legacy_plausible = records > 0, cd_plausible = records > 0;
      const uint32_t w = header_.width ? static_cast<uint32_t>(*header_.width) : 1u << 14;
      const uint32_t h = header_.height ? static_cast<uint32_t>(*header_.height) : 1u << 14;
      for (size_t i = 0; i < records; ++i) {
        const Record r = load_record(bytes.data() + i * record_bytes);
        if ((r.data >> 18) != 0) legacy_plausible = false;
        if ((r.data >> 28) > 1 || (r.data & 0x3FFF) >= w || ((r.data >> 14) & 0x3FFF) >= h)
          cd_plausible = false;
      }
      if (cd_plausible && legacy_plausible) {
        legacy = !(percent.is_dat || header_.width);
        reason = legacy ? "records fit both layouts and the header is not Prophesee's"
                        : "records fit both layouts; the header is Prophesee's";
      } else {
        legacy = legacy_plausible;
        reason = legacy ? "records use only bits 0..17" : "records use bits above 17";
      }
    }
    legacy_ = legacy;
    header_.format = legacy ? StreamFormat::dat_legacy : StreamFormat::dat_cd;
    header_.detail = "layout: " + reason;
  }

  template <bool legacy>
  size_t decode(const uint8_t* bytes, size_t records, Event* out) {
    size_t n = 0;
    for (size_t i = 0; i < records; ++i) {
      const Record r = load_record(bytes + i * record_bytes);
      uint32_t x, y, p;
      if constexpr (legacy) {
        x = r.data & 0x1FF;
        y = (r.data >> 9) & 0xFF;
        p = r.data >> 17;  // above 1 when bits the legacy layout lacks are set: a bad record
      } else {
        x = r.data & 0x3FFF;
        y = (r.data >> 14) & 0x3FFF;
        p = r.data >> 28;
      }
      int64_t t = time_base_ + r.t;
      const bool ok = x < limit_x_ && y < limit_y_ && p <= 1 && t >= last_t_;
      if (!ok) [[unlikely]] {
        if (!accept_slow(r, x, y, p, t, source_.offset() + i * record_bytes)) continue;
      }
      last_t_ = t;
      out[n++] = Event{t, static_cast<uint16_t>(x), static_cast<uint16_t>(y),
                       static_cast<int8_t>(p ? 1 : -1), Camera::left};
    }
    return n;
  }

  // The rare cases: a 32-bit time wrap (accepted) or a bad record (thrown, or counted and dropped).
  bool accept_slow(const Record& r, uint32_t x, uint32_t y, uint32_t p, int64_t& t,
                   uint64_t offset) {
    const auto where = FileLocation::byte(offset);
    // First: with bits the legacy layout lacks, its x and y are no coordinates either.
    if (p > 1 && legacy_) {
      bad_record(where, BadRecordKind::bad_value,
                 fmt::format("data 0x{:08x} uses bits above 17, which the legacy layout does not "
                             "have ({}): a CD-layout file? (--dat-layout cd)",
                             r.data, header_.detail));
      return false;
    }
    if (x >= limit_x_ || y >= limit_y_) {
      bad_record(
          where, BadRecordKind::outside_sensor,
          fmt::format("event at ({}, {}) outside the {}x{} sensor", x, y, limit_x_, limit_y_));
      return false;
    }
    if (p > 1) {
      bad_record(where, BadRecordKind::bad_value, fmt::format("polarity {} (expected 0 or 1)", p));
      return false;
    }
    if (t < last_t_) {
      constexpr int64_t half_range = int64_t{1} << 31;
      if (last_t_ - t > half_range) {  // the u32 microsecond counter wrapped (every 71 minutes)
        time_base_ += int64_t{1} << 32;
        t = time_base_ + r.t;
        return true;
      }
      bad_record(where, BadRecordKind::time_backwards,
                 fmt::format("timestamp {} us after {} us", t, last_t_));
      return false;
    }
    return true;
  }

  bool legacy_ = false;
  int64_t last_t_ = std::numeric_limits<int64_t>::min();
  int64_t time_base_ = 0;
};

}  // namespace

std::unique_ptr<EventReader> make_dat_reader(ByteSource source, const PercentHeader& header,
                                             const ReadOptions& options) {
  return std::make_unique<DatReader>(std::move(source), header, options);
}

}  // namespace threefold
