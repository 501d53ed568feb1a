// The real recordings of ../shared/streams, written by other people's tools.
#include <gtest/gtest.h>

#include "io/open_reader.hpp"
#include "io/stereo_source.hpp"
#include "io/stream_stats.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

class RecordedStreams : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::streams_dir();
    if (dir_.empty()) GTEST_SKIP() << "../shared/streams is missing; set THREEFOLD_STREAMS_DIR";
  }
  StreamStats stats_of(const std::string& name, const ReadOptions& options = {}) {
    auto reader = open_reader(dir_ / name, options);
    StreamStats stats;
    EventChunk chunk;
    while (reader->read(chunk)) stats.add(chunk.events);
    return stats;
  }
  std::filesystem::path dir_;
};

TEST_F(RecordedStreams, Gen3Evt2) {
  auto reader = open_reader(dir_ / "gen3_640x480.evt2.raw");
  EXPECT_EQ(reader->header().format, StreamFormat::evt2);
  const auto s = stats_of("gen3_640x480.evt2.raw");
  EXPECT_EQ(s.all.events, 539481u);
  EXPECT_LT(s.all.max_x, 640);
  EXPECT_LT(s.all.max_y, 480);
  EXPECT_NEAR(s.all.span_us(), 50000, 1000);
}

TEST_F(RecordedStreams, Gen41Evt3SpansAbout9MsNot54) {
  const auto s = stats_of("gen41_1280x720.evt3.raw");
  EXPECT_EQ(s.all.events, 219596u);
  EXPECT_NEAR(s.all.span_us(), 8800, 100);
  EXPECT_LT(s.all.max_x, 1280);
  EXPECT_LT(s.all.max_y, 720);
}

TEST_F(RecordedStreams, NcarsDat) {
  auto reader = open_reader(dir_ / "ncars_sample.cd.dat");
  EXPECT_EQ(reader->header().format, StreamFormat::dat_cd);
  EXPECT_EQ(stats_of("ncars_sample.cd.dat").all.events, 2009u);
}

TEST_F(RecordedStreams, NstLogoStereoWithCameraOneLeft) {
  ReadOptions options;
  options.left_camera_id = 1;
  const auto s = stats_of("nstlogo_disp12-8-3.stereo.txt", options);
  EXPECT_EQ(s.all.events, 2600u);
  EXPECT_EQ(s.per_camera[0].events, 1290u);
  EXPECT_EQ(s.per_camera[1].events, 1310u);
}

TEST_F(RecordedStreams, MovingPersonsOneBased) {
  ReadOptions options;
  options.one_based = true;
  options.width = 128;
  options.height = 128;
  const auto s = stats_of("moving_persons.stereo.txt", options);
  EXPECT_EQ(s.all.events, 61947u);
  EXPECT_EQ(s.per_camera[0].events, 32419u);
  EXPECT_EQ(s.per_camera[1].events, 29528u);
  EXPECT_EQ(s.all.max_x, 127);
  EXPECT_EQ(s.all.min_x, 0);
}

TEST_F(RecordedStreams, SmallInputMergesInCanonicalOrder) {
  auto source = StereoSource::open_single(dir_ / "small_input.stereo.txt", {});
  EventChunk chunk;
  std::vector<Event> events;
  while (source.read(chunk)) events.insert(events.end(), chunk.events.begin(), chunk.events.end());
  ASSERT_EQ(events.size(), 8u);
  for (size_t i = 1; i < events.size(); ++i)
    EXPECT_FALSE(canonical_before(events[i], events[i - 1])) << i;
}

}  // namespace
}  // namespace threefold
