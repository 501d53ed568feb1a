// Feeds arbitrary bytes to the testbench-file reader. It may only refuse them with a
// TestbenchError naming the file, line and key; anything else (a crash, a sanitizer report, an
// exception of another type) is a bug.
#include <cstddef>
#include <cstdint>

#include "file/testbench_file.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = threefold::fuzz::input_file(data, size, "tb.yaml");
  try {
    threefold::testbench::read_testbench(path);
  } catch (const threefold::testbench::TestbenchError&) {
  }
  return 0;
}
