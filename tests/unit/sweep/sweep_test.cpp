// Sweep files (testbench/sweep/sweep_file.hpp): grid expansion, listed points, streams, and the
// errors FILE:LINE: KEY: what; the Pareto front of a sweep's results.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "file/testbench_file.hpp"
#include "sweep/sweep_file.hpp"
#include "sweep/sweep_results.hpp"

namespace threefold::sweep {
namespace {

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "sweep_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    read_sweep_file(write_file("bad.yaml", text));
  } catch (const testbench::TestbenchError& e) {
    const std::string what = e.what();
    return what.substr(what.find("bad.yaml"));
  }
  return "no error";
}

const char* const two_streams =
    "design: streaming\n"
    "streams:\n"
    "  a: {left: l.dat, right: r.dat}\n"
    "  b: {file: s.txt, sensor: 128x128, one_based: true, left_camera: 1}\n";

TEST(SweepFile, GridIsEveryCombinationFirstParameterSlowestThenEachStream) {
  const SweepSpec spec = read_sweep_file(write_file(
      "grid.yaml", std::string(two_streams) + "grid:\n  P: [1, 2]\n  depth.c: [4, 8]\n"));
  ASSERT_EQ(spec.points.size(), 8u);
  EXPECT_EQ(point_text(spec.points[0]), "P=1 depth.c=4 stream=a");
  EXPECT_EQ(point_text(spec.points[1]), "P=1 depth.c=4 stream=b");
  EXPECT_EQ(point_text(spec.points[2]), "P=1 depth.c=8 stream=a");
  EXPECT_EQ(point_text(spec.points[7]), "P=2 depth.c=8 stream=b");
  ASSERT_EQ(spec.streams.size(), 2u);
  EXPECT_EQ(spec.streams[0].files.size(), 2u);
  EXPECT_EQ(spec.streams[0].files[0].filename(), "l.dat");
  EXPECT_EQ(spec.streams[1].read.width, 128);
  EXPECT_TRUE(spec.streams[1].read.one_based);
  EXPECT_EQ(spec.streams[1].read.left_camera_id, 1);
}

TEST(SweepFile, ListedPointsFollowTheGridAndKeepTheirStreamAndTheBoardDefaults) {
  const SweepSpec spec = read_sweep_file(write_file(
      "list.yaml", std::string(two_streams) +
                       "board: {host_pipe_ns_per_word: 5}\n"
                       "grid:\n  stream: [b]\n  P: [3]\n"
                       "points:\n  - {P: 7, stream: a}\n  - {board.host_pipe_ns_per_word: 20, "
                       "stream: a}\n"));
  ASSERT_EQ(spec.points.size(), 3u);
  EXPECT_EQ(point_text(spec.points[0]), "P=3 board.host_pipe_ns_per_word=5.000000 stream=b");
  EXPECT_EQ(point_text(spec.points[1]), "P=7 board.host_pipe_ns_per_word=5.000000 stream=a");
  EXPECT_EQ(point_text(spec.points[2]), "board.host_pipe_ns_per_word=20 stream=a");
}

TEST(SweepFile, ErrorsNameTheLineAndTheKey) {
  EXPECT_EQ(error_of("design: fast\nstreams:\n  a: {file: x}\n"),
            "bad.yaml:1: design: no design 'fast' (designs: simple, hostpipes, combined, "
            "channels, streaming)");
  EXPECT_EQ(error_of("design: streaming\n"),
            "bad.yaml:1: streams: missing: the recordings to run on");
  EXPECT_EQ(error_of(std::string(two_streams) + "grid:\n  depth.c: [4, 0]\n"),
            "bad.yaml:6: grid.depth.c[1]: must be at least 1, not 0");
  EXPECT_EQ(error_of(std::string(two_streams) + "grid:\n  stream: [c]\n"),
            "bad.yaml:6: grid.stream[0]: no stream 'c' (streams: a, b)");
  EXPECT_EQ(error_of(std::string(two_streams) + "grid:\n  2P: [1]\n"),
            "bad.yaml:6: grid.2P: a parameter is a kernel define (NAME), depth.CHANNEL, "
            "board.FIGURE or stream");
  EXPECT_EQ(error_of(std::string(two_streams) + "sweeps: 3\n"),
            "bad.yaml:5: sweeps: unknown key (allowed: design, board, streams, grid, points)");
  EXPECT_EQ(error_of("design: streaming\nstreams:\n  a: {left: l.dat}\n"),
            "bad.yaml:3: streams.a: needs left: and right:, or file:");
  EXPECT_EQ(error_of("design: streaming\nstreams:\n  a: {file: s, sensor: 12}\n"),
            "bad.yaml:3: streams.a.sensor: '12' is not a size WxH (e.g. 320x240)");
}

nlohmann::json result(double alm, double m20k, double rate, bool identical = true) {
  return {{"resources", {{"alm_share", alm}, {"m20k_share", m20k}}},
          {"input_rate_mev_per_s", rate},
          {"identical_to_reference", identical},
          {"fits", alm <= 0.7 && m20k <= 0.7}};
}

TEST(SweepResults, ParetoFrontKeepsWhatNothingBeatsOnBothAxes) {
  std::vector<nlohmann::json> results = {
      result(0.20, 0.30, 10),         // 0: on the front (smallest)
      result(0.25, 0.35, 9),          // 1: dominated by 0
      result(0.40, 0.20, 20),         // 2: on the front (share 0.40, faster)
      result(0.50, 0.50, 20),         // 3: dominated by 2 (same rate, larger)
      result(0.60, 0.10, 30),         // 4: on the front
      result(0.80, 0.10, 50),         // 5: does not fit (ALMs over 70%)
      result(0.10, 0.10, 99, false),  // 6: differs from the reference
  };
  results.push_back({{"error", "deadlock"}});  // 7: failed
  EXPECT_EQ(pareto_front(results), (std::vector<size_t>{0, 2, 4}));
}

}  // namespace
}  // namespace threefold::sweep
