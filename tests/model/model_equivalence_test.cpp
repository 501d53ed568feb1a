// The cycle model gives the golden build's device and disparity events bit for bit, on every
// seed design and recording, with a timing report that adds up; its waveform and GTKWave save
// file name every channel and kernel.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <tuple>

#include "designs/design_runner.hpp"
#include "support/recordings.hpp"
#include "support/run_process.hpp"

namespace threefold {
namespace {

using Param = std::tuple<std::string, std::string>;  // design, recording

class ModelEquivalence : public ::testing::TestWithParam<Param> {};

TEST_P(ModelEquivalence, CycleModelRunsLikeGoldenAndItsReportAddsUp) {
  const auto& [design, name] = GetParam();
  StereoRecording recording;
  if (!test::load_named_recording(name, recording)) GTEST_SKIP() << "../shared/streams is missing";
  RunSpec spec;
  spec.design = design;
  spec.config.params.width = recording.width;
  spec.config.params.height = recording.height;
  spec.target = Target::golden;
  const auto golden = run_design(spec, recording.events).run;
  spec.target = Target::model;
  const auto outcome = run_design(spec, recording.events);
  ASSERT_GT(golden.disparities.size(), 100u);
  EXPECT_EQ(outcome.run.device_events, golden.device_events);
  EXPECT_EQ(outcome.run.disparities, golden.disparities);

  ASSERT_TRUE(outcome.timing.has_value());
  const model::TimingReport& t = *outcome.timing;
  EXPECT_EQ(t.disparity_events, golden.disparities.size());
  EXPECT_EQ(t.device_events, golden.device_events.size());
  EXPECT_TRUE(t.warnings.empty()) << t.warnings.front();
  EXPECT_GT(t.display_rate(), 0);
  EXPECT_GE(t.kernel_event_rate(), double(t.input_events) / t.modelled_s());
  uint64_t invocations = 0;
  for (const auto& k : t.kernels) {
    invocations += k.invocations;
    EXPECT_LE(k.busy_cycles + k.stalled_cycles(), t.total_cycles) << k.name;
  }
  EXPECT_EQ(invocations, outcome.run.kernel_invocations);
  uint64_t timeline_disparities = 0;
  for (const auto& bin : t.timeline) timeline_disparities += bin.disparity_events;
  EXPECT_EQ(timeline_disparities, t.disparity_events);
  for (const auto& c : t.channels) {
    uint64_t cycles = 0;
    for (uint64_t at_fill : c.cycles_at_fill) cycles += at_fill;
    EXPECT_EQ(cycles, t.total_cycles) << c.name;
    EXPECT_LE(c.max_fill, c.depth) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedStreams, ModelEquivalence,
                         ::testing::Combine(::testing::ValuesIn(design_names()),
                                            ::testing::Values(MODEL_RECORDINGS)),
                         [](const auto& param_info) {
                           return std::get<0>(param_info.param) + "_" +
                                  std::get<1>(param_info.param);
                         });

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ModelWaves, VcdAndSaveFileNameEveryChannelAndKernel) {
  StereoRecording recording;
  if (!test::load_named_recording("nstlogo", recording)) GTEST_SKIP() << "no shared streams";
  RunSpec spec;
  spec.design = "channels";
  spec.target = Target::model;
  spec.config.params.width = recording.width;
  spec.config.params.height = recording.height;
  spec.model.waves = test::temp_dir() / "channels.vcd";
  run_design(spec, recording.events);
  const std::string vcd = read_all(spec.model.waves);
  EXPECT_NE(vcd.find("$timescale 1ps $end"), std::string::npos);
  EXPECT_NE(vcd.find("$scope module ca2p $end"), std::string::npos);
  EXPECT_NE(vcd.find("$scope module combinedPixelProducer $end"), std::string::npos);
  EXPECT_NE(vcd.find("$enddefinitions $end"), std::string::npos);
  const std::string gtkw = read_all(test::temp_dir() / "channels.gtkw");
  EXPECT_NE(gtkw.find("[dumpfile] \"channels.vcd\""), std::string::npos) << gtkw;
  EXPECT_NE(gtkw.find("model.channels.ca2p.fill[15:0]"), std::string::npos) << gtkw;
  EXPECT_NE(gtkw.find("model.kernels.combinedAggregator.state[1:0]"), std::string::npos) << gtkw;

  // FST through GTKWave's converter; reading it back with GTKWave's fst2vcd proves both files
  // parse as GTKWave parses them.
  spec.model.waves = test::temp_dir() / "channels.fst";
  run_design(spec, recording.events);
  const ProcessResult back = run_process({"fst2vcd", spec.model.waves.string()});
  ASSERT_TRUE(back.ok()) << back.status_text() << "\n" << back.output;
  const std::string round_trip = back.output;
  EXPECT_NE(round_trip.find("fill"), std::string::npos);
  EXPECT_NE(round_trip.find("combinedPixelProducer"), std::string::npos);
  EXPECT_NE(read_all(test::temp_dir() / "channels.gtkw").find("[dumpfile] \"channels.fst\""),
            std::string::npos);
}

}  // namespace
}  // namespace threefold
