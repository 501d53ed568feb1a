// Writing events and reading them back gives the same events, for every writer.
#include <gtest/gtest.h>

#include <random>

#include "io/event_writer.hpp"
#include "io/open_reader.hpp"
#include "io/stereo_source.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

std::vector<Event> random_events(size_t count, int width, int height, bool stereo, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Event> events;
  int64_t t = 1000;
  for (size_t i = 0; i < count; ++i) {
    t += std::uniform_int_distribution<int>(0, 3)(rng);  // many equal timestamps
    Event e;
    e.t_us = t;
    e.x = static_cast<uint16_t>(std::uniform_int_distribution<int>(0, width - 1)(rng));
    e.y = static_cast<uint16_t>(std::uniform_int_distribution<int>(0, height - 1)(rng));
    e.polarity = std::bernoulli_distribution(0.5)(rng) ? 1 : -1;
    e.camera = stereo && std::bernoulli_distribution(0.5)(rng) ? Camera::right : Camera::left;
    events.push_back(e);
  }
  return events;
}

struct Case {
  StreamFormat format;
  int width, height;
};

class RoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(RoundTrip, MonoEventsComeBackIdentical) {
  const Case c = GetParam();
  const auto events = random_events(20000, c.width, c.height, false, 7);
  const auto path = test::temp_dir() / "events.out";
  {
    auto writer = open_writer(path, c.format, {.width = c.width, .height = c.height});
    writer->write(events);
    writer->finish();
  }
  auto reader = open_reader(path);
  EXPECT_EQ(reader->header().format, c.format);
  const auto back = test::read_all(*reader, 777);  // odd chunk size: chunk edges must not matter
  ASSERT_EQ(back.size(), events.size());
  for (size_t i = 0; i < events.size(); ++i) ASSERT_EQ(back[i], events[i]) << "event " << i;
}

INSTANTIATE_TEST_SUITE_P(Writers, RoundTrip,
                         ::testing::Values(Case{StreamFormat::dat_cd, 1280, 720},
                                           Case{StreamFormat::dat_legacy, 320, 240},
                                           Case{StreamFormat::text, 640, 480},
                                           Case{StreamFormat::csv, 640, 480}),
                         [](const auto& param_info) {
                           switch (param_info.param.format) {
                             case StreamFormat::dat_cd:
                               return std::string("DatCd");
                             case StreamFormat::dat_legacy:
                               return std::string("DatLegacy");
                             case StreamFormat::csv:
                               return std::string("Csv");
                             default:
                               return std::string("Text");
                           }
                         });

TEST(RoundTripStereo, TextWithCameraAndGroundTruthColumns) {
  auto events = random_events(5000, 320, 240, true, 11);
  std::vector<float> truth;
  for (size_t i = 0; i < events.size(); ++i) truth.push_back(static_cast<float>(i % 40) * 0.25f);
  const auto path = test::temp_dir() / "stereo.txt";
  {
    auto writer =
        open_writer(path, StreamFormat::text, {.camera_column = true, .ground_truth_column = true});
    writer->write(events, truth);
    writer->finish();
  }
  auto reader = open_reader(path);
  EXPECT_TRUE(reader->header().has_camera_column);
  EXPECT_TRUE(reader->header().has_ground_truth);
  std::vector<float> truth_back;
  const auto back = test::read_all(*reader, 1000, &truth_back);
  ASSERT_EQ(back, events);
  EXPECT_EQ(truth_back, truth);
}

TEST(RoundTripStereo, LegacyDatWithoutHeaderHintsIsDetectedFromRecords) {
  // The seed's simulator writes one header line that threefold's writer does not: rebuild it.
  std::vector<uint8_t> bytes;
  test::append_text(bytes, "% produced by somebody else\n");
  bytes.push_back(0x00);
  bytes.push_back(0x08);
  const auto events = random_events(500, 320, 240, false, 3);
  for (const Event& e : events) {
    test::append_u32(bytes, static_cast<uint32_t>(e.t_us));
    test::append_u32(bytes, e.x | uint32_t{e.y} << 9 | uint32_t{e.polarity > 0} << 17);
  }
  const auto path = test::write_file("legacy.dat", bytes);
  auto reader = open_reader(path);
  EXPECT_EQ(reader->header().format, StreamFormat::dat_legacy) << reader->header().detail;
  EXPECT_EQ(test::read_all(*reader), events);
}

TEST(RoundTripStereo, CephisHeaderMeansLegacy) {
  std::vector<uint8_t> bytes;
  test::append_text(bytes, "% produced by Cephis\n");
  bytes.push_back(0x00);
  bytes.push_back(0x08);
  test::append_u32(bytes, 5);
  test::append_u32(bytes, 300 | 200 << 9 | 1 << 17);
  auto reader = open_reader(test::write_file("cephis.dat", bytes));
  const auto events = test::read_all(*reader);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0], (Event{5, 300, 200, 1, Camera::left}));
}

TEST(RoundTripStereo, LegacyLayoutRejectsCoordinatesItCannotHold) {
  const auto path = test::temp_dir() / "wide.dat";
  auto writer = open_writer(path, StreamFormat::dat_legacy);
  const std::vector<Event> wide{{0, 600, 10, 1, Camera::left}};
  EXPECT_THROW(writer->write(wide), std::runtime_error);
}

}  // namespace
}  // namespace threefold
