// A testbench buffer's initial bytes, as its fill says (little-endian, lane by lane; a 3-vector's
// fourth lane is zero).
//
// zeros   every byte 0.
// ramp    element i, every lane: start + i * step. Integer lanes are computed modulo 2^64 and
//         keep their low bytes (they wrap around: a uchar ramp goes 254, 255, 0, 1); float lanes
//         are computed in double and rounded to the type.
// random  splitmix64 (Steele, Lea, Flood 2014), state = seed, one draw per lane, element by
//         element and lane by lane:
//             state += 0x9E3779B97F4A7C15; z = state;
//             z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9;
//             z = (z ^ (z >> 27)) * 0x94D049BB133111EB;
//             draw = z ^ (z >> 31)
//         Integers, uniform in [min, max]: span = max - min + 1 (modulo 2^64); a draw below
//         (2^64 - span) % span is rejected and drawn again; the lane is min + draw % span (the
//         whole draw when span is 2^64). Floats, uniform in [min, max): u = (draw >> 11) * 2^-53,
//         lane = min + u * (max - min) in double, rounded to the type; a lane that rounds to max
//         becomes the largest value of the type below max.
// file    the file's bytes, zero-padded to count * element size; a longer file is an error.
// events  read with threefold's event readers; each event stores its fields in order, each one
//         lane (t in microseconds, x, y, p +1/-1, polarity01 0/1, camera 0 left 1 right, zero);
//         an integer lane that cannot hold its value is an error naming the event (0-based).
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "file/testbench_detail.hpp"
#include "io/open_reader.hpp"

namespace threefold::testbench {
namespace {

using detail::fail;
using detail::number_str;

YamlPlace with_key(YamlPlace place, const std::string& suffix) {
  place.key += suffix;
  return place;
}

uint64_t element_count(const BufferSpec& b) {
  if (!b.count) fail(with_key(b.place, ".count"), "missing (the number of elements)");
  return *b.count;
}

size_t total_bytes(const BufferSpec& b) {
  return static_cast<size_t>(element_count(b)) * static_cast<size_t>(b.type.bytes());
}

// The fourth lane of a 3-vector.
void pad_vector(std::vector<std::byte>& out, const ElementType& type) {
  if (type.lanes == 3) detail::append_integer_lane(out, 0, type.scalar_bytes());
}

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  uint64_t state_;
};

std::vector<std::byte> ramp_bytes(const BufferSpec& b, const RampFill& ramp) {
  std::vector<std::byte> out;
  out.reserve(total_bytes(b));
  const bool is_float = b.type.is_float();
  const int bytes = b.type.scalar_bytes();
  const uint64_t start = is_float ? 0 : detail::integer_bits(ramp.start);
  const uint64_t step = is_float ? 0 : detail::integer_bits(ramp.step);
  const uint64_t count = element_count(b);
  for (uint64_t i = 0; i < count; ++i) {
    for (int lane = 0; lane < b.type.lanes; ++lane) {
      if (!is_float) {
        detail::append_integer_lane(out, start + i * step, bytes);
        continue;
      }
      const double value = ramp.start + static_cast<double>(i) * ramp.step;
      if (const auto problem = detail::lane_problem(b.type.scalar, value))
        fail(with_key(b.place, ".fill"), fmt::format("element {}: {}", i, *problem));
      detail::append_lane(out, b.type.scalar, value);
    }
    pad_vector(out, b.type);
  }
  return out;
}

std::vector<std::byte> random_bytes(const BufferSpec& b, const RandomFill& random) {
  std::vector<std::byte> out;
  out.reserve(total_bytes(b));
  SplitMix64 generator(random.seed);
  const bool floats = b.type.is_float();
  const bool is_float = b.type.scalar == "float";
  const int bytes = b.type.scalar_bytes();
  const uint64_t low = floats ? 0 : detail::integer_bits(random.min);
  const uint64_t span = floats ? 0 : detail::integer_bits(random.max) - low + 1;
  const uint64_t threshold = span == 0 ? 0 : (0 - span) % span;
  const uint64_t count = element_count(b);
  for (uint64_t i = 0; i < count; ++i) {
    for (int lane = 0; lane < b.type.lanes; ++lane) {
      if (!floats) {
        uint64_t draw = generator.next();
        while (draw < threshold) draw = generator.next();
        detail::append_integer_lane(out, span == 0 ? draw : low + draw % span, bytes);
        continue;
      }
      const double u = static_cast<double>(generator.next() >> 11) * 0x1p-53;
      double value = random.min + u * (random.max - random.min);
      if (is_float) {
        float f = static_cast<float>(value);
        const auto max = static_cast<float>(random.max);
        if (f >= max && random.max > random.min)
          f = std::nextafter(max, -std::numeric_limits<float>::infinity());
        value = f;
      } else if (value >= random.max && random.max > random.min) {
        value = std::nextafter(random.max, -std::numeric_limits<double>::infinity());
      }
      detail::append_lane(out, b.type.scalar, value);
    }
    pad_vector(out, b.type);
  }
  return out;
}

std::vector<std::byte> raw_bytes(const BufferSpec& b, const RawFill& raw) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(raw.file.c_str(), "rb"),
                                                             &std::fclose);
  if (!file)
    fail(raw.place, fmt::format("cannot read {}: {}", raw.file.string(), std::strerror(errno)));
  const size_t size = total_bytes(b);
  std::vector<std::byte> out(size + 1);
  const size_t n = std::fread(out.data(), 1, out.size(), file.get());
  if (std::ferror(file.get()))
    fail(raw.place, fmt::format("cannot read {}: {}", raw.file.string(), std::strerror(errno)));
  if (n > size) {
    std::fseek(file.get(), 0, SEEK_END);
    const long file_size = std::ftell(file.get());
    fail(raw.place,
         fmt::format("{} holds {} bytes, more than the buffer's {} ({} {})", raw.file.string(),
                     file_size, size, element_count(b), b.type.str()));
  }
  out.resize(size);
  std::fill(out.begin() + static_cast<std::ptrdiff_t>(n), out.end(), std::byte{0});
  return out;
}

enum class Field { t, x, y, p, polarity01, camera, zero };

Field field_of(const std::string& name) {
  if (name == "t") return Field::t;
  if (name == "x") return Field::x;
  if (name == "y") return Field::y;
  if (name == "p") return Field::p;
  if (name == "polarity01") return Field::polarity01;
  if (name == "camera") return Field::camera;
  return Field::zero;
}

int64_t field_value(const Event& e, Field field) {
  switch (field) {
    case Field::t:
      return e.t_us;
    case Field::x:
      return e.x;
    case Field::y:
      return e.y;
    case Field::p:
      return e.polarity;
    case Field::polarity01:
      return e.polarity > 0 ? 1 : 0;
    case Field::camera:
      return static_cast<int64_t>(e.camera);
    case Field::zero:
      break;
  }
  return 0;
}

// Whether an integer lane of `type` holds `value` (floats hold every event value).
struct LaneRange {
  explicit LaneRange(const ElementType& type) {
    const int bits = 8 * type.scalar_bytes();
    if (type.is_float() || (type.is_signed() && bits == 64)) return;
    if (type.is_signed()) {
      low = -(int64_t{1} << (bits - 1));
      high = (int64_t{1} << (bits - 1)) - 1;
    } else {
      low = 0;
      if (bits < 64) high = (int64_t{1} << bits) - 1;
    }
  }
  bool holds(int64_t value) const { return value >= low && value <= high; }
  int64_t low = std::numeric_limits<int64_t>::min();
  int64_t high = std::numeric_limits<int64_t>::max();
};

std::vector<std::byte> event_bytes(BufferSpec& b, const EventFill& fill) {
  const ElementType& type = b.type;
  const int bytes = type.scalar_bytes();
  const bool is_float = type.is_float();
  const LaneRange range(type);
  std::vector<Field> fields;
  for (const std::string& name : fill.fields) fields.push_back(field_of(name));
  std::vector<std::byte> out;
  uint64_t events = 0;
  try {
    const auto reader = open_reader(fill.file);
    EventChunk chunk;
    const uint64_t limit = fill.limit_events.value_or(std::numeric_limits<uint64_t>::max());
    while (events < limit && reader->read(chunk)) {
      for (const Event& e : chunk.events) {
        if (events == limit) break;
        for (size_t f = 0; f < fields.size(); ++f) {
          const int64_t value = field_value(e, fields[f]);
          if (!range.holds(value)) {
            fail(fill.place, fmt::format("event {}: {} = {}", events, fill.fields[f],
                                         detail::lane_problem(type.scalar, value).value_or("?")));
          }
          if (is_float)
            detail::append_lane(out, type.scalar, static_cast<double>(value));
          else
            detail::append_integer_lane(out, static_cast<uint64_t>(value), bytes);
        }
        pad_vector(out, type);
        ++events;
      }
    }
  } catch (const StreamError& e) {
    fail(fill.place, e.what());
  }
  if (events == 0) fail(fill.place, fmt::format("{} holds no events", fill.file.string()));
  const uint64_t needed = type.lanes == 1 ? events * fill.fields.size() : events;
  if (!b.count) b.count = needed;
  if (*b.count < needed) {
    fail(fill.place, fmt::format("{} events need {} {} elements, more than the count {}", events,
                                 needed, type.str(), *b.count));
  }
  out.resize(total_bytes(b), std::byte{0});
  return out;
}

}  // namespace

std::vector<std::byte> fill_buffer(BufferSpec& buffer) {
  if (const auto* events = std::get_if<EventFill>(&buffer.fill))
    return event_bytes(buffer, *events);
  if (const auto* ramp = std::get_if<RampFill>(&buffer.fill)) return ramp_bytes(buffer, *ramp);
  if (const auto* random = std::get_if<RandomFill>(&buffer.fill))
    return random_bytes(buffer, *random);
  if (const auto* raw = std::get_if<RawFill>(&buffer.fill)) return raw_bytes(buffer, *raw);
  return std::vector<std::byte>(total_bytes(buffer), std::byte{0});
}

}  // namespace threefold::testbench
