// Two golden kernel libraries in one process keep their own program-scope channels: g++ made
// the channel registry a process-wide unique symbol, so the second library reported the first's
// channels too (and read them after the first was unloaded: AddressSanitizer's find).
#include <gtest/gtest.h>

#include "golden/golden_library.hpp"

namespace threefold {
namespace {

PortableProgram channels_program(const std::string& ca2p_depth) {
  PortableProgram program;
  program.file = "stereo/channels.cl";
  program.defines = {{"CA2P_DEPTH", ca2p_depth}};
  program.kernels = {"combinedAggregator", "combinedPixelProducer"};
  return program;
}

TEST(GoldenLibrary, EachLibraryReportsOnlyItsOwnChannels) {
  const auto first = load_golden_library(channels_program("8"));
  const auto second = load_golden_library(channels_program("16"));
  for (const auto* library : {first.get(), second.get()}) {
    ASSERT_EQ(library->function<int()>("tf_golden_channel_count")(), 1);
    size_t size = 0, max_fill = 0;
    EXPECT_STREQ(library->function<const char*(int, size_t*, size_t*)>("tf_golden_channel")(
                     0, &size, &max_fill),
                 "ca2p");
  }
}

}  // namespace
}  // namespace threefold
