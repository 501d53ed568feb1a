#pragma once
// Private helpers shared by the testbench-file sources (not part of the reader's interface):
// error raising, number printing, and the lane encoder the fills and encode_value share.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "file/testbench_file.hpp"

namespace threefold::testbench::detail {

// Throws TestbenchError("PLACE: MESSAGE").
[[noreturn]] void fail(const YamlPlace& place, const std::string& message);

// A number as a user wrote it: 64, -3, 1.5, 1e+39.
std::string number_str(double value);
// "a, b, c"
std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");

// Why `value` cannot be stored in one lane of `scalar` ("300 does not fit uchar (0 to 255)",
// "1.5 is not a whole number (int)"), or nothing when it can.
std::optional<std::string> lane_problem(const std::string& scalar, double value);
std::optional<std::string> lane_problem(const std::string& scalar, int64_t value);
// "0 to 255"
std::string integer_range(const std::string& scalar);

// Appends one lane, little-endian. Integer lanes take the low bytes of `bits` (two's
// complement); the value must already be checked with lane_problem.
void append_integer_lane(std::vector<std::byte>& out, uint64_t bits, int bytes);
void append_lane(std::vector<std::byte>& out, const std::string& scalar, double value);
// The two's-complement bits of a whole number in [-2^63, 2^64).
uint64_t integer_bits(double value);

}  // namespace threefold::testbench::detail
