#pragma once
// The three-way verdict of a testbench (DESIGN 8): a library function returning a typed result;
// the tools print it and map it to named exit statuses, tests assert the status.
#include <string>
#include <vector>

#include "runner/testbench_run.hpp"

namespace threefold::testbench {

// Exit statuses of `run --testbench`, `verify --testbench` and `depths --testbench`, and of
// `verify` on the seed designs (usage errors are 2, CLI11's). paper_order_differs: with
// --expect-paper-order, the model's display rates do not rank simple < combined < channels.
enum class VerifyStatus : int {
  identical = 0,
  error = 1,
  different = 3,
  deadlock = 4,
  timeout = 5,
  paper_order_differs = 6
};

struct Verdict {
  // One line per differing buffer: "out[3] = 7 (golden) vs 9 (model)".
  std::vector<std::string> differences;
  bool identical() const { return differences.empty(); }
  VerifyStatus status() const {
    return identical() ? VerifyStatus::identical : VerifyStatus::different;
  }
};

// Every buffer of `compare` in each run against the first run's, and every `expect` file
// against every run.
Verdict judge(const Testbench& testbench, const std::vector<TestbenchRun>& runs);

// One element of a buffer as text: "7", "1.5", "(1, 2, 3, 4)" for vectors.
std::string format_element(const ElementType& type, const std::byte* element);

// Writes a `dump` entry: raw bytes, or for .csv one element per line (lanes comma-separated).
void write_dump(const Testbench& testbench, const DumpSpec& dump,
                const std::vector<std::byte>& bytes);

}  // namespace threefold::testbench
