#include "runner/verdict.hpp"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "support/text_file.hpp"

namespace threefold::testbench {
namespace {

std::string format_lane(const ElementType& type, const std::byte* lane) {
  const size_t bytes = size_t(type.scalar_bytes());
  if (type.is_float()) {
    if (bytes == 4) {
      float f;
      std::memcpy(&f, lane, 4);
      return fmt::format("{}", f);
    }
    double d;
    std::memcpy(&d, lane, 8);
    return fmt::format("{}", d);
  }
  uint64_t raw = 0;
  std::memcpy(&raw, lane, bytes);
  if (!type.is_signed()) return fmt::format("{}", raw);
  const int shift = int(64 - 8 * bytes);
  return fmt::format("{}", shift > 0 ? int64_t(raw << shift) >> shift : int64_t(raw));
}

// The first element that differs, or "" when the buffers are equal.
std::string first_difference(const ElementType& type, const std::string& name,
                             const std::vector<std::byte>& a, const std::vector<std::byte>& b,
                             const std::string& label_a, const std::string& label_b) {
  if (a.size() != b.size())
    return fmt::format("{}: {} bytes ({}) vs {} bytes ({})", name, a.size(), label_a, b.size(),
                       label_b);
  const size_t element = size_t(type.bytes());
  for (size_t at = 0; at < a.size(); ++at) {
    if (a[at] == b[at]) continue;
    const size_t index = at / element;
    return fmt::format("{}[{}] = {} ({}) vs {} ({})", name, index,
                       format_element(type, a.data() + index * element), label_a,
                       format_element(type, b.data() + index * element), label_b);
  }
  return "";
}

}  // namespace

std::string format_element(const ElementType& type, const std::byte* element) {
  if (type.lanes == 1) return format_lane(type, element);
  std::string text = "(";
  for (int lane = 0; lane < type.lanes; ++lane)
    text += (lane ? ", " : "") +
            format_lane(type, element + size_t(lane) * size_t(type.scalar_bytes()));
  return text + ")";
}

Verdict judge(const Testbench& testbench, const std::vector<TestbenchRun>& runs) {
  Verdict verdict;
  for (size_t i = 1; i < runs.size(); ++i)
    for (const std::string& name : testbench.compare) {
      std::string difference =
          first_difference(testbench.buffer(name)->type, name, runs.front().buffers.at(name),
                           runs[i].buffers.at(name), runs.front().target, runs[i].target);
      if (!difference.empty()) verdict.differences.push_back(std::move(difference));
    }
  for (const ExpectedFile& expected : testbench.expected) {
    const std::string text = read_text_file(expected.file);
    const auto* data = reinterpret_cast<const std::byte*>(text.data());
    const std::vector<std::byte> want(data, data + text.size());
    for (const TestbenchRun& run : runs) {
      std::string difference =
          first_difference(testbench.buffer(expected.buffer)->type, expected.buffer, want,
                           run.buffers.at(expected.buffer), expected.file.filename().string(),
                           run.target);
      if (!difference.empty()) verdict.differences.push_back(std::move(difference));
    }
  }
  return verdict;
}

void write_dump(const Testbench& testbench, const DumpSpec& dump,
                const std::vector<std::byte>& bytes) {
  std::ofstream out(dump.file, std::ios::binary);
  if (!out)
    throw std::runtime_error(
        fmt::format("{}: cannot write {}", dump.place.str(), dump.file.string()));
  if (dump.file.extension() != ".csv") {
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return;
  }
  const ElementType& type = testbench.buffer(dump.buffer)->type;
  const size_t element = size_t(type.bytes()), lane_bytes = size_t(type.scalar_bytes());
  for (size_t at = 0; at + element <= bytes.size(); at += element) {
    for (int lane = 0; lane < type.lanes; ++lane)
      out << (lane ? "," : "") << format_lane(type, bytes.data() + at + size_t(lane) * lane_bytes);
    out << '\n';
  }
}

}  // namespace threefold::testbench
