// Feeds arbitrary bytes to the sweep-file reader. It may only refuse them with a TestbenchError
// naming the file, line and key; anything else (a crash, a sanitizer report, an exception of
// another type) is a bug.
#include <cstddef>
#include <cstdint>

#include "file/testbench_file.hpp"
#include "fuzz_input_file.hpp"
#include "sweep/sweep_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = threefold::fuzz::input_file(data, size, "sweep.yaml");
  try {
    threefold::sweep::read_sweep_file(path);
  } catch (const threefold::testbench::TestbenchError&) {
  }
  return 0;
}
