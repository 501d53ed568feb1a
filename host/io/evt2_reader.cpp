// Prophesee EVT 2.0 RAW: 32-bit little-endian words, type in bits 31..28.
// CD_OFF/CD_ON: t[5:0] in 27..22, x in 21..11, y in 10..0. EVT_TIME_HIGH: t[33:6] in 27..0.
#include <fmt/format.h>

#include <cstring>
#include <limits>

#include "io/binary_readers.hpp"

namespace threefold {
namespace {

constexpr size_t word_bytes = 4;
enum : uint32_t {
  cd_off = 0x0,
  cd_on = 0x1,
  time_high = 0x8,
  ext_trigger = 0xA,
  others = 0xE,
  continued = 0xF,
};

class Evt2Reader final : public EventReader {
 public:
  Evt2Reader(ByteSource source, const PercentHeader& percent, const ReadOptions& options)
      : EventReader(std::move(source), options) {
    header_.format = StreamFormat::evt2;
    adopt_geometry(percent);
  }

  bool read(EventChunk& chunk, size_t max_events) override {
    chunk.clear();
    chunk.events.resize(max_events);
    Event* out = chunk.events.data();
    size_t n = 0;
    while (n < max_events) {
      const auto bytes = whole_units(word_bytes, "word");
      if (bytes.empty()) break;
      const size_t words = std::min(bytes.size() / word_bytes, max_events - n);
      const uint64_t base_offset = source_.offset();
      for (size_t i = 0; i < words; ++i) {
        uint32_t w;
        std::memcpy(&w, bytes.data() + i * word_bytes, word_bytes);
        const uint32_t type = w >> 28;
        if (type <= cd_on) {
          const uint32_t x = (w >> 11) & 0x7FF, y = w & 0x7FF;
          const int64_t t = time_high_us_ | ((w >> 22) & 0x3F);
          if (x < limit_x_ && y < limit_y_ && t >= last_t_) [[likely]] {
            last_t_ = t;
            out[n++] = Event{t, static_cast<uint16_t>(x), static_cast<uint16_t>(y),
                             static_cast<int8_t>(type == cd_on ? 1 : -1), Camera::left};
          } else {
            reject(x, y, t, base_offset + i * word_bytes);
          }
        } else if (type == time_high) {
          set_time_high(w & 0x0FFFFFFF, base_offset + i * word_bytes);
        } else if (type == ext_trigger) {
          ++trigger_words_;
        } else if (type == others || type == continued) {
          ++other_words_;
        } else {
          bad_record(FileLocation::byte(base_offset + i * word_bytes),
                     BadRecordKind::unknown_event_type,
                     fmt::format("unknown EVT 2.0 word type 0x{:x} (word 0x{:08x})", type, w));
        }
      }
      source_.consume(words * word_bytes);
    }
    chunk.events.resize(n);
    return n > 0;
  }

 private:
  void set_time_high(uint32_t value, uint64_t offset) {
    constexpr int64_t period_us = int64_t{1} << 34;
    int64_t t = wrap_base_us_ + (int64_t{value} << 6);
    if (t < time_high_us_) {
      if (time_high_us_ - t > period_us / 2) {  // the 34-bit time base wrapped
        wrap_base_us_ += period_us;
        t += period_us;
      } else {
        bad_record(FileLocation::byte(offset), BadRecordKind::time_backwards,
                   fmt::format("EVT_TIME_HIGH steps back from {} us to {} us", time_high_us_, t));
        return;
      }
    }
    time_high_us_ = t;
  }

  void reject(uint32_t x, uint32_t y, int64_t t, uint64_t offset) {
    const auto where = FileLocation::byte(offset);
    if (x >= limit_x_ || y >= limit_y_) {
      bad_record(
          where, BadRecordKind::outside_sensor,
          fmt::format("event at ({}, {}) outside the {}x{} sensor", x, y, limit_x_, limit_y_));
    } else {
      bad_record(where, BadRecordKind::time_backwards,
                 fmt::format("timestamp {} us after {} us", t, last_t_));
    }
  }

  int64_t time_high_us_ = 0;
  int64_t wrap_base_us_ = 0;
  int64_t last_t_ = std::numeric_limits<int64_t>::min();
};

}  // namespace

std::unique_ptr<EventReader> make_evt2_reader(ByteSource source, const PercentHeader& header,
                                              const ReadOptions& options) {
  return std::make_unique<Evt2Reader>(std::move(source), header, options);
}

}  // namespace threefold
