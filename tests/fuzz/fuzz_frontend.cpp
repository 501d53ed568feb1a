// Feeds arbitrary bytes to the SDK front end as a kernel file. It may only answer with IR or a
// FrontendError holding compiler-style diagnostics; a crash, a sanitizer report or another
// exception is a bug.
#include <cstddef>
#include <cstdint>

#include "frontend/sdk_frontend.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace threefold;
  const auto path = fuzz::input_file(data, size, "kernel.cl");
  try {
    model::compile_sdk_source({path, {}, {}, {}});
  } catch (const model::FrontendError&) {
  }
  return 0;
}
