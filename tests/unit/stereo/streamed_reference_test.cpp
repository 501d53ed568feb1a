// The streamed software reference: every stage accounts for its events, and reading in chunks
// and writing as it goes gives the in-memory reference's events and files byte for byte.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "io/event_writer.hpp"
#include "io/stereo_source.hpp"
#include "sim/event_simulator.hpp"
#include "stereo/disparity_io.hpp"
#include "stereo/streamed_reference.hpp"
#include "support/test_files.hpp"

namespace threefold {
namespace {

Event ev(int64_t t, int x, int y, int p = 1) {
  return Event{t, uint16_t(x), uint16_t(y), int8_t(p), Camera::left};
}

TEST(AggregationCounts, EveryInputEventIsOutMergedOrHeld) {
  PolarityAggregator agg(8, 8, 100, Camera::left);
  std::vector<PixelEvent> out;
  agg.push(ev(10, 1, 1), out);
  agg.push(ev(20, 1, 1, -1), out);  // merges into (1, 1), the newest pixel
  agg.push(ev(30, 2, 2), out);
  agg.push(ev(40, 1, 1), out);  // merges into (1, 1), not the newest
  AggregationCounts c = agg.counts();
  EXPECT_EQ(c.in_events, 4u);
  EXPECT_EQ(c.merged_events, 2u);
  EXPECT_EQ(c.held_pixels, 2u);
  EXPECT_EQ(c.expired_pixels, 0u);
  EXPECT_TRUE(c.balanced());
  agg.push(ev(135, 3, 3), out);  // (2, 2) at 30 < 135 - 100 expires; (1, 1) at 40 stays
  c = agg.counts();
  EXPECT_EQ(c.expired_pixels, 1u);
  EXPECT_EQ(c.held_pixels, 2u);
  EXPECT_TRUE(c.balanced());
  agg.flush(out);
  c = agg.counts();
  EXPECT_EQ(c.flushed_pixels, 2u);
  EXPECT_EQ(c.held_pixels, 0u);
  EXPECT_EQ(out.size(), c.expired_pixels + c.flushed_pixels);
  EXPECT_TRUE(c.balanced());
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(StreamedReference, ChunksInAndWritesAsItGoesGiveTheInMemoryReferenceByteForByte) {
  SimConfig config;
  config.width = 96;
  config.height = 72;
  config.duration_s = 0.25;
  const SimulationResult scene = simulate(config);
  const auto dir = test::temp_dir();
  std::vector<Event> all;
  for (size_t c = 0; c < 2; ++c) {
    const SimulatedCamera& camera = scene.cameras[c];
    WriteOptions options;
    options.width = config.width;
    options.height = config.height;
    auto writer =
        open_writer(dir / (c == 0 ? "left.dat" : "right.dat"), StreamFormat::dat_cd, options);
    writer->write(camera.events);
    writer->finish();
    all.insert(all.end(), camera.events.begin(), camera.events.end());
  }
  std::sort(all.begin(), all.end(), canonical_before);
  // More than a few of the source's chunks, so expiry and matching run across chunk ends.
  ASSERT_GT(all.size(), 3 * EventReader::default_chunk_events);

  StereoParams params;
  params.width = config.width;
  params.height = config.height;
  SoftwarePipeline pipeline(params);
  std::vector<DisparityEvent> expected;
  pipeline.push(all, expected);
  pipeline.finish(expected);
  write_disparity_binary(dir / "in_memory.bin", expected, params.width, params.height);
  write_disparity_csv(dir / "in_memory.csv", expected);

  auto source = StereoSource::open_pair(dir / "left.dat", dir / "right.dat", {});
  DisparityWriter writer(dir / "streamed.bin", dir / "streamed.csv", params.width, params.height);
  std::vector<DisparityEvent> streamed;
  uint64_t progress_calls = 0, last_progress = 0;
  const StreamedReferenceRun run = run_reference_streamed(
      source, params,
      [&](std::span<const DisparityEvent> events) {
        writer.write(events);
        streamed.insert(streamed.end(), events.begin(), events.end());
      },
      [&](uint64_t input_events) {
        EXPECT_GT(input_events, last_progress);
        last_progress = input_events;
        ++progress_calls;
      });
  writer.close();

  ASSERT_GT(expected.size(), 1000u);
  EXPECT_EQ(streamed, expected);
  EXPECT_EQ(writer.events_written(), expected.size());
  EXPECT_EQ(file_bytes(dir / "streamed.bin"), file_bytes(dir / "in_memory.bin"));
  EXPECT_EQ(file_bytes(dir / "streamed.csv"), file_bytes(dir / "in_memory.csv"));
  EXPECT_GE(progress_calls, 4u);
  EXPECT_EQ(last_progress, all.size());

  EXPECT_EQ(run.counts.input_events, all.size());
  EXPECT_EQ(run.counts.disparity_events, expected.size());
  EXPECT_TRUE(run.accounting.balanced());
  const StageAccounting in_memory = pipeline.accounting();
  for (size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(run.accounting.aggregation[c].in_events, in_memory.aggregation[c].in_events);
    EXPECT_EQ(run.accounting.aggregation[c].merged_events, in_memory.aggregation[c].merged_events);
    EXPECT_GT(run.accounting.aggregation[c].merged_events, 0u);
    EXPECT_GT(run.accounting.aggregation[c].expired_pixels, 0u);
  }
  EXPECT_EQ(run.accounting.disparity_out_events, expected.size());
  EXPECT_EQ(run.accounting.disparity_out_events + run.accounting.right_frame_updates,
            run.accounting.aggregated_events());
}

}  // namespace
}  // namespace threefold
