// The model build's IR (after the HLS transforms, the IR the estimator analyses), compiled
// natively and run untimed, gives the golden build's device and disparity events bit for bit.
#include <gtest/gtest.h>

#include <tuple>

#include "designs/design_runner.hpp"
#include "support/recordings.hpp"

namespace threefold {
namespace {

using Param = std::tuple<std::string, std::string>;  // design, recording

class IrEquivalence : public ::testing::TestWithParam<Param> {};

TEST_P(IrEquivalence, ModelIrRunsLikeGolden) {
  const auto& [design, name] = GetParam();
  StereoRecording recording;
  if (!test::load_named_recording(name, recording)) GTEST_SKIP() << "../shared/streams is missing";
  RunSpec spec;
  spec.design = design;
  spec.config.params.width = recording.width;
  spec.config.params.height = recording.height;
  spec.target = Target::golden;
  const auto golden = run_design(spec, recording.events).run;
  spec.target = Target::ir;
  const auto ir = run_design(spec, recording.events).run;
  ASSERT_GT(golden.disparities.size(), 100u);
  EXPECT_EQ(ir.device_events, golden.device_events);
  EXPECT_EQ(ir.disparities, golden.disparities);
}

INSTANTIATE_TEST_SUITE_P(SharedStreams, IrEquivalence,
                         ::testing::Combine(::testing::ValuesIn(design_names()),
                                            ::testing::Values("nstlogo", "moving_persons")),
                         [](const auto& param_info) {
                           return std::get<0>(param_info.param) + "_" +
                                  std::get<1>(param_info.param);
                         });

}  // namespace
}  // namespace threefold
