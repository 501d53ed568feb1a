// What must not change the output: the scan's unroll factor, the host's packet size, and the PoCL
// execution mode (concurrent kernels or the sequential fallback).
#include <gtest/gtest.h>

#include "designs/design_runner.hpp"
#include "support/recordings.hpp"

namespace threefold {
namespace {

class KernelParameters : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::load_named_recording("moving_persons", recording_))
      GTEST_SKIP() << "no shared streams";
  }
  DesignRun run(const std::string& design, Target target, int unroll = 0,
                size_t packet = default_packet_events, PoclMode mode = PoclMode::automatic) {
    RunSpec spec;
    spec.design = design;
    spec.target = target;
    spec.config.params.width = recording_.width;
    spec.config.params.height = recording_.height;
    spec.config.scan_unroll = unroll;
    spec.config.packet_events = packet;
    spec.pocl_mode = mode;
    RunOutcome outcome = run_design(spec, recording_.events);
    last_mode_ = outcome.execution_mode;
    return std::move(outcome.run);
  }
  StereoRecording recording_;
  std::string last_mode_;
};

TEST_F(KernelParameters, UnrollFactorChangesNothing) {
  for (const std::string& design : design_names()) {
    for (Target target : {Target::golden, Target::pocl}) {
      const DesignRun full = run(design, target);
      for (int unroll : {1, 7}) {
        const DesignRun other = run(design, target, unroll);
        EXPECT_EQ(other.device_events, full.device_events) << design << " unroll " << unroll;
        EXPECT_EQ(other.disparities, full.disparities) << design << " unroll " << unroll;
      }
    }
  }
}

TEST_F(KernelParameters, PacketSizeChangesNothingForCanonicalDesigns) {
  for (const char* design : {"combined", "channels"}) {
    const DesignRun base = run(design, Target::golden);
    for (size_t packet : {size_t{1}, size_t{333}, size_t{100000}}) {
      const DesignRun other = run(design, Target::golden, 0, packet);
      EXPECT_EQ(other.disparities, base.disparities) << design << " packet " << packet;
    }
  }
}

TEST_F(KernelParameters, PoclSequentialFallbackGivesTheSameEvents) {
  for (const char* design : {"hostpipes", "channels"}) {
    const DesignRun concurrent =
        run(design, Target::pocl, 0, default_packet_events, PoclMode::concurrent);
    EXPECT_NE(last_mode_.find("concurrently"), std::string::npos) << last_mode_;
    const DesignRun sequential =
        run(design, Target::pocl, 0, default_packet_events, PoclMode::sequential);
    EXPECT_NE(last_mode_.find("SEQUENTIAL FALLBACK"), std::string::npos) << last_mode_;
    EXPECT_EQ(sequential.device_events, concurrent.device_events) << design;
    EXPECT_EQ(sequential.disparities, concurrent.disparities) << design;
  }
}

TEST_F(KernelParameters, ShallowChannelDepthStillRunsOnPocl) {
  RunSpec spec;
  spec.design = "channels";
  spec.target = Target::pocl;
  spec.config.params.width = recording_.width;
  spec.config.params.height = recording_.height;
  spec.config.ca2p_depth = 1;
  spec.pocl_mode = PoclMode::concurrent;
  const auto shallow = run_design(spec, recording_.events).run;
  EXPECT_EQ(shallow.disparities, run("channels", Target::golden).disparities);
}

}  // namespace
}  // namespace threefold
