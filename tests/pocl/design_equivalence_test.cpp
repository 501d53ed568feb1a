// Every seed design: the golden build and the PoCL build give bit-identical device events and
// disparity events, and agree with the software reference (identically where the host keeps the
// canonical order; as the same aggregated events otherwise).
#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include "designs/design_runner.hpp"
#include "support/recordings.hpp"

namespace threefold {
namespace {

using Param = std::tuple<std::string, std::string>;  // design, recording

RunSpec spec_for(const std::string& design, Target target, const StereoRecording& recording) {
  RunSpec spec;
  spec.design = design;
  spec.target = target;
  spec.config.params.width = recording.width;
  spec.config.params.height = recording.height;
  return spec;
}

std::vector<PixelEvent> sorted(std::vector<PixelEvent> events) {
  std::sort(events.begin(), events.end(), [](const PixelEvent& a, const PixelEvent& b) {
    return std::tuple(a.t_us, int(a.camera), a.y, a.x) <
           std::tuple(b.t_us, int(b.camera), b.y, b.x);
  });
  return events;
}

class DesignEquivalence : public ::testing::TestWithParam<Param> {};

TEST_P(DesignEquivalence, GoldenAndPoclAreBitIdenticalAndMatchTheReference) {
  const auto& [design, name] = GetParam();
  StereoRecording recording;
  if (!test::load_named_recording(name, recording)) GTEST_SKIP() << "../shared/streams is missing";
  const auto golden = run_design(spec_for(design, Target::golden, recording), recording.events).run;
  const auto pocl = run_design(spec_for(design, Target::pocl, recording), recording.events).run;
  const auto reference =
      run_design(spec_for("software", Target::golden, recording), recording.events).run;

  ASSERT_GT(golden.disparities.size(), 100u);
  EXPECT_EQ(golden.device_events, pocl.device_events);
  EXPECT_EQ(golden.disparities, pocl.disparities);
  if (golden.canonical_order) {
    EXPECT_EQ(golden.disparities, reference.disparities);
    if (golden.device_stage == "aggregated") {
      EXPECT_EQ(golden.device_events, reference.device_events);
    }
  } else {
    EXPECT_EQ(sorted(golden.device_events), sorted(reference.device_events));
  }
  std::printf("%s on %s: %zu input, %zu %s, %zu disparity events; identical to the reference: %s\n",
              design.c_str(), name.c_str(), recording.events.size(), golden.device_events.size(),
              golden.device_stage.c_str(), golden.disparities.size(),
              golden.disparities == reference.disparities ? "yes" : "no");
}

std::string param_name(const ::testing::TestParamInfo<Param>& info) {
  return std::get<0>(info.param) + "_" + std::get<1>(info.param);
}

const auto designs = ::testing::ValuesIn(design_names());
// The bundled scene takes 25-50 s per design: its own binary, labelled slow as well as pocl.
#ifdef THREEFOLD_BUNDLED_SCENE
INSTANTIATE_TEST_SUITE_P(BundledScene, DesignEquivalence,
                         ::testing::Combine(designs, ::testing::Values("scene")), param_name);
#else
INSTANTIATE_TEST_SUITE_P(SharedStreams, DesignEquivalence,
                         ::testing::Combine(designs,
                                            ::testing::Values("nstlogo", "moving_persons")),
                         param_name);
#endif

}  // namespace
}  // namespace threefold
