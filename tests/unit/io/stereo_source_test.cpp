// The canonical merged order of DESIGN 2.1: by time, left before right on equal time, file order
// otherwise; from two files or from one file with a camera column.
#include <gtest/gtest.h>

#include "io/stereo_source.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

std::vector<Event> read_merged(StereoSource& source, size_t chunk) {
  std::vector<Event> out;
  EventChunk c;
  while (source.read(c, chunk)) out.insert(out.end(), c.events.begin(), c.events.end());
  return out;
}

TEST(StereoSource, LeftBeforeRightOnEqualTimesFromOneFile) {
  // Right events listed first at t = 10; file order kept among same-camera equal times.
  const auto path = test::write_file(
      "s.txt", "10 1 1 1 1\n10 2 2 1 0\n10 3 3 1 0\n10 4 4 1 1\n12 5 5 1 1\n11 6 6 1 0\n");
  for (size_t chunk : {1u, 2u, 100u}) {
    auto source = StereoSource::open_single(path, {});
    const auto events = read_merged(source, chunk);
    ASSERT_EQ(events.size(), 6u);
    const int expected_x[] = {2, 3, 1, 4, 6, 5};
    for (size_t i = 0; i < 6; ++i)
      EXPECT_EQ(events[i].x, expected_x[i]) << "chunk " << chunk << " i " << i;
  }
}

TEST(StereoSource, PairOfFilesMergesWithCameraSet) {
  const auto left = test::write_file("l.txt", "5 1 0 1\n9 2 0 1\n9 3 0 0\n");
  const auto right = test::write_file("r.txt", "1 7 0 1\n9 8 0 1\n20 9 0 0\n");
  auto source = StereoSource::open_pair(left, right, {});
  const auto events = read_merged(source, 2);
  ASSERT_EQ(events.size(), 6u);
  const int expected_x[] = {7, 1, 2, 3, 8, 9};
  const Camera expected_camera[] = {Camera::right, Camera::left,  Camera::left,
                                    Camera::left,  Camera::right, Camera::right};
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(events[i].x, expected_x[i]);
    EXPECT_EQ(events[i].camera, expected_camera[i]);
  }
}

TEST(StereoSource, LeftCameraIdIsAnOption) {
  const auto path = test::write_file("ids.txt", "1 1 1 0 1\n2 2 2 0 0\n");
  ReadOptions options;
  options.left_camera_id = 1;
  auto source = StereoSource::open_single(path, options);
  const auto events = read_merged(source, 10);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].camera, Camera::left);
  EXPECT_EQ(events[1].camera, Camera::right);
}

TEST(StereoSource, MonoFileIsNotStereo) {
  const auto path = test::write_file("mono.txt", "1 1 1 1\n");
  EXPECT_THROW(StereoSource::open_single(path, {}), StreamError);
}

}  // namespace
}  // namespace threefold
