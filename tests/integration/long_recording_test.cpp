// Recordings longer than the kernels' 32-bit times: the seed designs keep times in epochs of
// 2^30 - 1 us and move a camera's stored times back when it enters the next one
// (kernels/stereo/deadline_scan.h); the host recovers full times (host/designs/device_time.hpp).
// A synthetic recording whose times pass 2^31 and 2^32 us gives the software reference's events
// on every design and build, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <tuple>

#include "designs/design_runner.hpp"
#include "designs/device_time.hpp"
#include "sim/event_simulator.hpp"

namespace threefold {
namespace {

constexpr int64_t two_pow_31_us = int64_t(1) << 31;
constexpr int64_t two_pow_32_us = int64_t(1) << 32;

// A 20 ms simulated scene played three times: across 2^31 us, across 2^32 us and across
// 2^32 + 2^31 us, each of which also holds an epoch boundary (2, 4 and 6 times 2^30 - 1 us), so
// pixels move epochs in the middle of a burst; the silences between bridged by one event per
// camera every 100 s, within the longest silence the kernels allow.
const std::vector<Event>& long_recording() {
  static const std::vector<Event> events = [] {
    SimConfig config;
    config.width = 64;
    config.height = 48;
    config.duration_s = 0.02;
    const SimulationResult scene = simulate(config);
    std::vector<Event> burst;
    for (const SimulatedCamera& camera : scene.cameras)
      burst.insert(burst.end(), camera.events.begin(), camera.events.end());
    std::sort(burst.begin(), burst.end(), canonical_before);
    const int64_t half_burst_us = burst.back().t_us / 2;
    std::vector<Event> all;
    int64_t last_us = -1;
    for (const int64_t centre_us : {two_pow_31_us, two_pow_32_us, two_pow_32_us + two_pow_31_us}) {
      const int64_t start_us = centre_us - half_burst_us;
      for (int64_t t = last_us + 100'000'000; last_us >= 0 && t < start_us; t += 100'000'000)
        for (Camera camera : {Camera::left, Camera::right})
          all.push_back(Event{t, 3, 5, 1, camera});
      for (Event e : burst) {
        e.t_us += start_us;
        all.push_back(e);
      }
      last_us = all.back().t_us;
    }
    return all;
  }();
  return events;
}

TEST(DeviceTime, FullTimesComeBackAcrossEveryWrap) {
  const std::vector<Event> events{{two_pow_31_us - 10, 0, 0, 1, Camera::left},
                                  {two_pow_31_us - 5, 0, 0, 1, Camera::right}};
  DeviceTimeUnwrapper times(events);
  // Steps of two and a half minutes, within the longest silence allowed, and the instants around
  // 2^31 and 2^32 us.
  std::vector<int64_t> steps{two_pow_31_us - 3, two_pow_31_us, two_pow_31_us + 7};
  for (int64_t t = two_pow_31_us + 7; t < two_pow_32_us - 1; t += 150'000'000) steps.push_back(t);
  for (int64_t t : {two_pow_32_us - 1, two_pow_32_us, two_pow_32_us + 100'000'000})
    steps.push_back(t);
  for (int64_t t : steps) EXPECT_EQ(times.full_time(Camera::left, device_time(t)), t);
  // The right camera keeps its own reference: still just before the first wrap.
  EXPECT_EQ(times.full_time(Camera::right, device_time(two_pow_31_us - 4)), two_pow_31_us - 4);
  // An expiry batch is not in time order: a step back comes back as a step back.
  EXPECT_EQ(times.full_time(Camera::left, device_time(two_pow_32_us + 99'000'000)),
            two_pow_32_us + 99'000'000);
}

TEST(DeviceTime, ALongerSilenceOfOneCameraIsRefusedNamingTheEvents) {
  const int64_t max_gap_us = max_event_gap_us(2000);
  EXPECT_GT(max_gap_us, 150'000'000);  // two and a half minutes of silence are fine
  const std::vector<Event> fine{{0, 0, 0, 1, Camera::left}, {max_gap_us, 0, 0, 1, Camera::left}};
  EXPECT_NO_THROW(check_device_time_window(fine, 2000));
  const std::vector<Event> silent{{0, 0, 0, 1, Camera::left},
                                  {10, 0, 0, 1, Camera::right},
                                  {max_gap_us + 1, 0, 0, 1, Camera::left}};
  try {
    check_device_time_window(silent, 2000);
    FAIL() << "a silence longer than the kernels allow ran";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("events 0 and 2 of the left camera"), std::string::npos)
        << e.what();
  }
  const std::vector<Event> negative{{-1, 0, 0, 1, Camera::left}};
  EXPECT_THROW(check_device_time_window(negative, 2000), std::runtime_error);
  EXPECT_THROW(check_device_time_window(fine, int64_t(1) << 29), std::runtime_error);
}

std::vector<PixelEvent> sorted(std::vector<PixelEvent> events) {
  std::sort(events.begin(), events.end(), [](const PixelEvent& a, const PixelEvent& b) {
    return std::tuple(a.t_us, int(a.camera), a.y, a.x) <
           std::tuple(b.t_us, int(b.camera), b.y, b.x);
  });
  return events;
}

using Param = std::tuple<std::string, Target>;

class LongRecording : public ::testing::TestWithParam<Param> {};

TEST_P(LongRecording, EveryBuildGivesTheReferenceAcrossTwoPow31AndTwoPow32) {
  const auto& [design, target] = GetParam();
  const std::vector<Event>& events = long_recording();
  ASSERT_LT(events.front().t_us, two_pow_31_us);
  ASSERT_GT(events.back().t_us, two_pow_32_us + two_pow_31_us);
  RunSpec spec;
  spec.config.params.width = 64;
  spec.config.params.height = 48;
  spec.design = "software";
  spec.target = Target::golden;
  const DesignRun reference = run_design(spec, events).run;
  spec.design = design;
  spec.target = target;
  const DesignRun run = run_design(spec, events).run;
  ASSERT_GT(reference.disparities.size(), 100u);
  const auto past = [](const auto& list, int64_t t_us) {
    return std::count_if(list.begin(), list.end(), [&](const auto& e) { return e.t_us > t_us; });
  };
  EXPECT_GT(past(reference.disparities, two_pow_32_us), 0);
  if (run.canonical_order) {
    EXPECT_EQ(run.disparities, reference.disparities);
    if (run.device_stage == "aggregated") {
      EXPECT_EQ(run.device_events, reference.device_events);
    }
  } else {
    EXPECT_EQ(sorted(run.device_events), sorted(reference.device_events));
  }
  std::printf(
      "%s on %s: %zu input events up to %lld us, %zu %s, %zu disparity events (%ld past "
      "2^32 us)\n",
      design.c_str(), target_name(target).data(), events.size(),
      static_cast<long long>(events.back().t_us), run.device_events.size(),
      run.device_stage.c_str(), run.disparities.size(), long(past(run.disparities, two_pow_32_us)));
}

INSTANTIATE_TEST_SUITE_P(SeedDesigns, LongRecording,
                         ::testing::Combine(::testing::ValuesIn(design_names()),
                                            ::testing::Values(Target::golden, Target::model,
                                                              Target::pocl)),
                         [](const auto& param_info) {
                           return std::get<0>(param_info.param) + "_" +
                                  std::string(target_name(std::get<1>(param_info.param)));
                         });

}  // namespace
}  // namespace threefold
