// OpenCL C element types of testbench buffers and arguments, and how numbers become their bytes:
// little-endian, integers two's complement, float and double IEEE 754; a 3-vector takes the room
// of 4 lanes (its fourth lane zero).
#include <fmt/format.h>

#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "file/testbench_detail.hpp"

namespace threefold::testbench {
namespace {

struct ScalarInfo {
  const char* name;
  int bytes;
  bool is_float, is_signed;
};

constexpr std::array<ScalarInfo, 10> scalars{{{"char", 1, false, true},
                                              {"uchar", 1, false, false},
                                              {"short", 2, false, true},
                                              {"ushort", 2, false, false},
                                              {"int", 4, false, true},
                                              {"uint", 4, false, false},
                                              {"long", 8, false, true},
                                              {"ulong", 8, false, false},
                                              {"float", 4, true, true},
                                              {"double", 8, true, true}}};

const ScalarInfo* scalar_info(const std::string& name) {
  for (const ScalarInfo& s : scalars)
    if (name == s.name) return &s;
  return nullptr;
}

const ScalarInfo& known_scalar(const std::string& name) {
  if (const ScalarInfo* s = scalar_info(name)) return *s;
  throw std::logic_error("testbench: not an element scalar type: " + name);
}

// 2^(8 * bytes - 1) for signed types, 2^(8 * bytes) for unsigned ones: exact as doubles.
double integer_limit(const ScalarInfo& s) {
  return std::ldexp(1.0, s.bytes * 8 - (s.is_signed ? 1 : 0));
}

}  // namespace

int ElementType::scalar_bytes() const { return known_scalar(scalar).bytes; }
int ElementType::bytes() const { return scalar_bytes() * (lanes == 3 ? 4 : lanes); }
std::string ElementType::str() const {
  return lanes == 1 ? scalar : scalar + std::to_string(lanes);
}
bool ElementType::is_float() const { return known_scalar(scalar).is_float; }
bool ElementType::is_signed() const { return known_scalar(scalar).is_signed; }

std::optional<ElementType> ElementType::parse(const std::string& spelling) {
  static const std::array<std::pair<const char*, const char*>, 5> two_words{{
      {"unsigned char", "uchar"},
      {"unsigned short", "ushort"},
      {"unsigned int", "uint"},
      {"unsigned long", "ulong"},
      {"signed char", "char"},
  }};
  for (const auto& [words, name] : two_words)
    if (spelling == words) return ElementType{name, 1};
  size_t digits = spelling.size();
  while (digits > 0 && spelling[digits - 1] >= '0' && spelling[digits - 1] <= '9') --digits;
  const std::string name = spelling.substr(0, digits);
  if (!scalar_info(name)) return std::nullopt;
  if (digits == spelling.size()) return ElementType{name, 1};
  const std::string width = spelling.substr(digits);
  for (const int lanes : {2, 3, 4, 8, 16})
    if (width == std::to_string(lanes)) return ElementType{name, lanes};
  return std::nullopt;
}

std::vector<std::byte> encode_value(const ElementType& type, const std::vector<double>& lanes,
                                    const YamlPlace& place) {
  if (lanes.size() != static_cast<size_t>(type.lanes)) {
    detail::fail(place, type.lanes == 1
                            ? fmt::format("{} takes one value, {} given", type.str(), lanes.size())
                            : fmt::format("{} takes {} values, {} given", type.str(), type.lanes,
                                          lanes.size()));
  }
  std::vector<std::byte> bytes;
  bytes.reserve(static_cast<size_t>(type.bytes()));
  for (size_t i = 0; i < lanes.size(); ++i) {
    if (const auto problem = detail::lane_problem(type.scalar, lanes[i]))
      detail::fail(place, type.lanes == 1 ? *problem : fmt::format("lane {}: {}", i, *problem));
    detail::append_lane(bytes, type.scalar, lanes[i]);
  }
  bytes.resize(static_cast<size_t>(type.bytes()), std::byte{0});  // a 3-vector's fourth lane
  return bytes;
}

namespace detail {

void fail(const YamlPlace& place, const std::string& message) {
  throw TestbenchError(place.str() + ": " + message);
}

std::string number_str(double value) {
  if (std::isfinite(value) && value == std::trunc(value) && std::fabs(value) < 0x1p64) {
    if (value >= 0x1p63) return std::to_string(static_cast<uint64_t>(value));
    if (value >= -0x1p63) return std::to_string(static_cast<int64_t>(value));
  }
  return fmt::format("{}", value);
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (size_t i = 0; i < items.size(); ++i) text += (i ? separator : "") + items[i];
  return text;
}

std::string integer_range(const std::string& scalar) {
  const ScalarInfo& s = known_scalar(scalar);
  if (!s.is_signed) {
    return fmt::format("0 to {}", s.bytes == 8 ? std::numeric_limits<uint64_t>::max()
                                               : (uint64_t{1} << (8 * s.bytes)) - 1);
  }
  const int64_t high =
      s.bytes == 8 ? std::numeric_limits<int64_t>::max() : (int64_t{1} << (8 * s.bytes - 1)) - 1;
  return fmt::format("{} to {}", -high - 1, high);
}

std::optional<std::string> lane_problem(const std::string& scalar, double value) {
  const ScalarInfo& s = known_scalar(scalar);
  if (!std::isfinite(value)) return fmt::format("{} is not a finite number", value);
  if (s.is_float) {
    if (s.bytes == 4 && std::fabs(value) > std::numeric_limits<float>::max())
      return fmt::format("{} does not fit float", number_str(value));
    return std::nullopt;
  }
  if (value != std::trunc(value))
    return fmt::format("{} is not a whole number ({})", number_str(value), scalar);
  const double limit = integer_limit(s);
  const double low = s.is_signed ? -limit : 0.0;
  if (value < low || value >= limit)
    return fmt::format("{} does not fit {} ({})", number_str(value), scalar, integer_range(scalar));
  return std::nullopt;
}

std::optional<std::string> lane_problem(const std::string& scalar, int64_t value) {
  const ScalarInfo& s = known_scalar(scalar);
  if (s.is_float) return std::nullopt;
  bool fits = true;
  if (s.bytes == 8) {
    fits = s.is_signed || value >= 0;
  } else if (s.is_signed) {
    const int64_t limit = int64_t{1} << (8 * s.bytes - 1);
    fits = value >= -limit && value < limit;
  } else {
    fits = value >= 0 && value < (int64_t{1} << (8 * s.bytes));
  }
  if (fits) return std::nullopt;
  return fmt::format("{} does not fit {} ({})", value, scalar, integer_range(scalar));
}

uint64_t integer_bits(double value) {
  return value < 0 ? static_cast<uint64_t>(static_cast<int64_t>(value))
                   : static_cast<uint64_t>(value);
}

void append_integer_lane(std::vector<std::byte>& out, uint64_t bits, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::byte>((bits >> (8 * i)) & 0xFF));
}

void append_lane(std::vector<std::byte>& out, const std::string& scalar, double value) {
  const ScalarInfo& s = known_scalar(scalar);
  if (!s.is_float) {
    append_integer_lane(out, integer_bits(value), s.bytes);
  } else if (s.bytes == 4) {
    append_integer_lane(out, std::bit_cast<uint32_t>(static_cast<float>(value)), 4);
  } else {
    append_integer_lane(out, std::bit_cast<uint64_t>(value), 8);
  }
}

}  // namespace detail
}  // namespace threefold::testbench
