// Feeds arbitrary bytes to a loader of the model's JSON data files (FUZZ_FORMAT board: a board
// profile, costs: a cost model). They refuse bad files with an exception derived from
// std::exception (the CLI prints its message); a crash or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string_view>

#include "cycle/board_profile.hpp"
#include "estimator/cost_model.hpp"
#include "fuzz_input_file.hpp"

#define STRINGIFY2(x) #x
#define STRINGIFY(x) STRINGIFY2(x)

// libsystemc.so (linked with the board profile's library) needs one; nothing elaborates here.
extern "C" int sc_main(int, char*[]) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace threefold;
  const auto path = fuzz::input_file(data, size, "data.json");
  try {
    if (std::string_view(STRINGIFY(FUZZ_FORMAT)) == "board")
      model::BoardProfile::load(path.string());
    else
      model::CostModel::load(path);
  } catch (const std::exception&) {
  }
  return 0;
}
