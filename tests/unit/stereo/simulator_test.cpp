// The scene simulator: deterministic for a seed, ground truth where it should be, knobs that act.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "io/open_reader.hpp"
#include "sim/event_simulator.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

SimConfig short_config() {
  SimConfig c;
  c.duration_s = 0.05;
  return c;
}

std::string bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

SimOutputPaths paths_in(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  return {dir / "left.dat", dir / "right.dat", dir / "truth.txt"};
}

TEST(Simulator, SameSeedGivesByteIdenticalFiles) {
  SimConfig c = short_config();
  c.jitter_us = 20;  // exercise every random knob
  c.noise_hz_per_pixel = 5;
  const auto a = paths_in(test::temp_dir() / "a"), b = paths_in(test::temp_dir() / "b"),
             other = paths_in(test::temp_dir() / "other");
  write_simulation(simulate(c), c, a, StreamFormat::dat_legacy);
  write_simulation(simulate(c), c, b, StreamFormat::dat_legacy);
  for (auto member : {&SimOutputPaths::left, &SimOutputPaths::right, &SimOutputPaths::truth}) {
    const std::string first = bytes_of(a.*member);
    EXPECT_GT(first.size(), 1000u);
    EXPECT_EQ(first, bytes_of(b.*member)) << (a.*member);
  }
  c.seed = 2;
  write_simulation(simulate(c), c, other, StreamFormat::dat_legacy);
  EXPECT_NE(bytes_of(a.left), bytes_of(other.left));
}

TEST(Simulator, WritesTheSeedsLegacyLayoutReadableBack) {
  const SimConfig c = short_config();
  const auto result = simulate(c);
  const auto paths = paths_in(test::temp_dir());
  write_simulation(result, c, paths, StreamFormat::dat_legacy);
  auto reader = open_reader(paths.left);
  EXPECT_EQ(reader->header().format, StreamFormat::dat_legacy);
  EXPECT_EQ(reader->header().width, 320);
  EXPECT_EQ(test::read_all(*reader), result.cameras[0].events);
}

TEST(Simulator, GroundTruthSweepsTheObjectsDisparityRange) {
  SimConfig c;
  c.duration_s = 1.0;
  c.step_us = 100;
  c.noise_hz_per_pixel = 0;
  const auto result = simulate(c);
  const auto& left = result.cameras[0];
  ASSERT_EQ(left.events.size(), left.ground_truth.size());
  float lowest = 1e9f, highest = 0;
  for (float d : left.ground_truth) {
    ASSERT_TRUE(std::isfinite(d));
    if (d > 10) lowest = std::min(lowest, d), highest = std::max(highest, d);
  }
  EXPECT_NEAR(lowest, 14.0, 0.5);
  EXPECT_NEAR(highest, 29.0, 0.5);
  for (size_t i = 1; i < left.events.size(); ++i)
    ASSERT_LE(left.events[i - 1].t_us, left.events[i].t_us);
}

TEST(Simulator, NoiseEventsHaveNoGroundTruth) {
  SimConfig c = short_config();
  c.noise_hz_per_pixel = 20;
  const auto result = simulate(c);
  size_t without = 0;
  for (float d : result.cameras[0].ground_truth) without += std::isnan(d);
  EXPECT_EQ(without, result.cameras[0].noise_events);
  EXPECT_NEAR(double(result.cameras[0].noise_events), 20.0 * 320 * 240 * 0.05, 400);
}

TEST(Simulator, ReadoutLimitDropsAndCounts) {
  SimConfig c = short_config();
  const auto unlimited = simulate(c);
  c.readout_limit_ev_per_s = 100000;  // 100 per ms
  const auto limited = simulate(c);
  const auto& u = unlimited.cameras[0];
  const auto& l = limited.cameras[0];
  EXPECT_GT(l.dropped_by_readout, 0u);
  EXPECT_EQ(l.events.size() + l.dropped_by_readout, u.events.size());
  EXPECT_LE(l.events.size(), size_t(100 * 51));
}

TEST(Simulator, SeedFramesMakeTrainsOfIdenticalEvents) {
  SimConfig c = short_config();
  c.seed_frames = true;
  c.noise_hz_per_pixel = 0;
  const auto result = simulate(c);
  const auto& events = result.cameras[0].events;
  ASSERT_FALSE(events.empty());
  size_t repeats = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].t_us % 1000, 0) << "frame timestamps at 1 kHz";
    if (i > 0 && events[i] == events[i - 1]) ++repeats;
  }
  EXPECT_GT(repeats, events.size() / 10);
}

TEST(Simulator, RefractoryPeriodSuppresses) {
  SimConfig c = short_config();
  c.refractory_us = 500;
  const auto result = simulate(c);
  EXPECT_GT(result.cameras[0].suppressed_by_refractory, 0u);
}

}  // namespace
}  // namespace threefold
