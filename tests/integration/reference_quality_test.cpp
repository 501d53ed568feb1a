// The software reference on the bundled scene and on the shared recordings: the accuracy the
// issue asks for, computed here from the data (nothing typed in).
#include <gtest/gtest.h>

#include <cstdlib>

#include "stereo/evaluation.hpp"
#include "stereo/software_pipeline.hpp"
#include "stereo/stereo_recording.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

std::filesystem::path scene_dir() { return test::binary_dir() / "scene"; }

std::vector<DisparityEvent> run_reference(const StereoRecording& recording, StereoParams params) {
  params.width = recording.width;
  params.height = recording.height;
  SoftwarePipeline pipeline(params);
  std::vector<DisparityEvent> out;
  pipeline.push(recording.events, out);
  pipeline.finish(out);
  return out;
}

TEST(ReferenceQuality, BundledSceneBeatsChanceByFar) {
  const auto dir = scene_dir();
  ASSERT_TRUE(std::filesystem::exists(dir / "left.dat")) << "the build generates " << dir;
  const auto recording = load_stereo_recording({dir / "left.dat", dir / "right.dat"}, {});
  EXPECT_EQ(recording.size_source, "header");
  const auto out = run_reference(recording, {});
  const auto r = evaluate(out, dir / "truth.txt", {});
  std::printf(
      "bundled scene: match rate %.2f%%, MAE %.3f px, 1PE %.2f%%, 2PE %.2f%%, density %.4f\n",
      100 * r.match_rate(), r.mean_abs_error(), 100 * r.one_pe(), 100 * r.two_pe(), r.density());
  EXPECT_GE(r.match_rate(), 0.50);
  EXPECT_EQ(r.evaluated + r.without_truth, r.disparity_events);
  EXPECT_GT(r.evaluated, r.disparity_events * 9 / 10);
}

TEST(ReferenceQuality, NstLogoPeaksAtTheThreePlanes) {
  const auto streams = test::streams_dir();
  if (streams.empty()) GTEST_SKIP() << "../shared/streams is missing";
  ReadOptions options;
  options.left_camera_id = 1;
  options.width = options.height = 128;
  const auto recording =
      load_stereo_recording({streams / "nstlogo_disp12-8-3.stereo.txt"}, options);
  const auto peaks = evaluate(run_reference(recording, {})).largest_peaks(3);
  ASSERT_EQ(peaks.size(), 3u);
  std::vector<int> expected{12, 8, 3};
  for (int plane : expected) {
    const bool found =
        std::any_of(peaks.begin(), peaks.end(), [&](int p) { return std::abs(p - plane) <= 1; });
    EXPECT_TRUE(found) << "no peak within 1 px of " << plane << "; peaks " << peaks[0] << ", "
                       << peaks[1] << ", " << peaks[2];
  }
}

TEST(ReferenceQuality, MovingPersonsDominantDisparityIsAbout13) {
  const auto streams = test::streams_dir();
  if (streams.empty()) GTEST_SKIP() << "../shared/streams is missing";
  ReadOptions options;
  options.one_based = true;
  options.width = options.height = 128;
  const auto recording = load_stereo_recording({streams / "moving_persons.stereo.txt"}, options);
  const int peak = evaluate(run_reference(recording, {})).largest_peaks(1).at(0);
  EXPECT_NEAR(peak, 13, 1);
}

}  // namespace
}  // namespace threefold
