// Prophesee EVT 3.0 RAW: 16-bit little-endian words, type in bits 15..12; a stateful,
// vectorised encoding. The 24-bit time is TIME_HIGH[11:0] << 12 | TIME_LOW[11:0]; it wraps only
// when TIME_HIGH goes backwards by more than half its range. TIME_LOW may step back a few
// microseconds inside one TIME_HIGH period on real sensors: that is not a wrap.
#include <fmt/format.h>

#include <cstring>
#include <limits>

#include "io/binary_readers.hpp"

namespace threefold {
namespace {

constexpr size_t word_bytes = 2;
constexpr size_t max_events_per_word = 12;
enum : uint16_t {
  addr_y = 0x0,
  addr_x = 0x2,
  vect_base_x = 0x3,
  vect_12 = 0x4,
  vect_8 = 0x5,
  time_low = 0x6,
  continued_4 = 0x7,
  time_high = 0x8,
  ext_trigger = 0xA,
  others = 0xE,
  continued_12 = 0xF,
};

class Evt3Reader final : public EventReader {
 public:
  Evt3Reader(ByteSource source, const PercentHeader& percent, const ReadOptions& options)
      : EventReader(std::move(source), options) {
    header_.format = StreamFormat::evt3;
    adopt_geometry(percent);
  }

  bool read(EventChunk& chunk, size_t max_events) override {
    chunk.clear();
    chunk.events.resize(max_events + max_events_per_word);
    out_ = chunk.events.data();
    n_ = 0;
    while (n_ < max_events) {
      const auto bytes = whole_units(word_bytes, "word");
      if (bytes.empty()) break;
      const size_t words = bytes.size() / word_bytes;
      const uint64_t base_offset = source_.offset();
      size_t i = 0;
      for (; i < words && n_ < max_events; ++i) {
        uint16_t w;
        std::memcpy(&w, bytes.data() + i * word_bytes, word_bytes);
        switch (w >> 12) {
          case addr_y:
            y_ = w & 0x7FF;
            break;
          case addr_x:
            emit(w & 0x7FFu, (w >> 11) & 1, base_offset + i * word_bytes);
            break;
          case vect_base_x:
            base_x_ = w & 0x7FF;
            vector_polarity_ = (w >> 11) & 1;
            break;
          case vect_12:
            emit_vector(w & 0xFFF, 12, base_offset + i * word_bytes);
            break;
          case vect_8:
            emit_vector(w & 0xFF, 8, base_offset + i * word_bytes);
            break;
          case time_low:
            set_time_low(w & 0xFFF);
            break;
          case time_high:
            set_time_high(w & 0xFFF, base_offset + i * word_bytes);
            break;
          case ext_trigger:
            ++trigger_words_;
            break;
          case continued_4:
          case others:
          case continued_12:
            ++other_words_;
            break;
          default:
            bad_record(FileLocation::byte(base_offset + i * word_bytes),
                       BadRecordKind::unknown_event_type,
                       fmt::format("unknown EVT 3.0 word type 0x{:x} (word 0x{:04x})", w >> 12, w));
        }
      }
      source_.consume(i * word_bytes);
    }
    chunk.events.resize(n_);
    return n_ > 0;
  }

 private:
  int64_t now() const { return wrap_base_us_ + (time_high_ << 12 | time_low_); }

  void set_time_low(int64_t value) {
    time_low_ = value;
    time_ = now();
  }

  void set_time_high(int64_t value, uint64_t offset) {
    constexpr int64_t high_range = 1 << 12;
    if (value < time_high_ && time_high_ - value > high_range / 2) {
      wrap_base_us_ += int64_t{1} << 24;
    } else if (value < time_high_) {
      bad_record(FileLocation::byte(offset), BadRecordKind::time_backwards,
                 fmt::format("EVT_TIME_HIGH steps back from {} to {}", time_high_, value));
      return;
    }
    time_high_ = value;
    time_ = now();
  }

  // The event time, with TIME_LOW back-steps within tolerance held at the newest time seen.
  bool event_time(uint64_t offset, int64_t& t) {
    t = time_;
    if (t >= last_t_) [[likely]]
      return true;
    if (last_t_ - t <= options_.evt3_backstep_tolerance_us) {
      ++held_time_events_;
      t = last_t_;
      return true;
    }
    bad_record(FileLocation::byte(offset), BadRecordKind::time_backwards,
               fmt::format("timestamp {} us after {} us", t, last_t_));
    return false;
  }

  void emit(uint32_t x, uint32_t polarity, uint64_t offset) {
    int64_t t;
    if (x >= limit_x_ || y_ >= limit_y_) [[unlikely]] {
      bad_record(
          FileLocation::byte(offset), BadRecordKind::outside_sensor,
          fmt::format("event at ({}, {}) outside the {}x{} sensor", x, y_, limit_x_, limit_y_));
      return;
    }
    if (!event_time(offset, t)) return;
    last_t_ = t;
    out_[n_++] = Event{t, static_cast<uint16_t>(x), static_cast<uint16_t>(y_),
                       static_cast<int8_t>(polarity ? 1 : -1), Camera::left};
  }

  void emit_vector(uint32_t mask, uint32_t width, uint64_t offset) {
    while (mask != 0) {
      const int bit = __builtin_ctz(mask);
      emit(base_x_ + static_cast<uint32_t>(bit), vector_polarity_, offset);
      mask &= mask - 1;
    }
    base_x_ += width;
  }

  Event* out_ = nullptr;
  size_t n_ = 0;
  uint32_t y_ = 0;
  uint32_t base_x_ = 0;
  uint32_t vector_polarity_ = 0;
  int64_t time_low_ = 0;
  int64_t time_high_ = 0;
  int64_t wrap_base_us_ = 0;
  int64_t time_ = 0;
  int64_t last_t_ = std::numeric_limits<int64_t>::min();
};

}  // namespace

std::unique_ptr<EventReader> make_evt3_reader(ByteSource source, const PercentHeader& header,
                                              const ReadOptions& options) {
  return std::make_unique<Evt3Reader>(std::move(source), header, options);
}

}  // namespace threefold
