// The software reference on the bundled scene at B = 2, D = 32, one core: input and disparity
// events per second (the seed's software version reached 50 thousand per second).
#include <benchmark/benchmark.h>

#include "stereo/software_pipeline.hpp"
#include "stereo/stereo_recording.hpp"

namespace threefold {
namespace {

const StereoRecording& scene() {
  static const StereoRecording recording =
      load_stereo_recording({std::string(THREEFOLD_SCENE_DIR) + "/left.dat",
                             std::string(THREEFOLD_SCENE_DIR) + "/right.dat"},
                            {});
  return recording;
}

void BM_SoftwareReference(benchmark::State& state) {
  const auto& recording = scene();
  StereoParams params;
  params.width = recording.width;
  params.height = recording.height;
  uint64_t inputs = 0, disparities = 0;
  std::vector<DisparityEvent> out;
  for (auto _ : state) {
    out.clear();
    SoftwarePipeline pipeline(params);
    pipeline.push(recording.events, out);
    pipeline.finish(out);
    inputs += recording.events.size();
    disparities += out.size();
  }
  state.counters["input_events_per_s"] =
      benchmark::Counter(double(inputs), benchmark::Counter::kIsRate);
  state.counters["disparity_events_per_s"] =
      benchmark::Counter(double(disparities), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SoftwareReference)->Unit(benchmark::kMillisecond);

// The host's own work in the seed's designs, per event the device hands back: level production
// and disparity (simple, combined, hostpipes), or disparity alone (channels). These are the
// figures of model/data/board_de5net.json's host_*_ns_per_event.
void host_stages(benchmark::State& state, bool levels_on_device) {
  const auto& recording = scene();
  StereoParams params;
  params.width = recording.width;
  params.height = recording.height;
  static const std::vector<PixelEvent> aggregated = [&] {
    std::vector<PixelEvent> events;
    std::vector<DisparityEvent> out;
    SoftwarePipeline pipeline(params);
    pipeline.record_aggregated(&events);
    pipeline.push(recording.events, out);
    pipeline.finish(out);
    return events;
  }();
  uint64_t events = 0;
  std::vector<DisparityEvent> out;
  for (auto _ : state) {
    out.clear();
    HostStages host(params);
    for (const PixelEvent& e : aggregated)
      levels_on_device ? host.push_level(e, out) : host.push(e, out);
    events += aggregated.size();
  }
  state.counters["s_per_event"] =
      benchmark::Counter(double(events), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_HostLevelAndDisparity(benchmark::State& state) { host_stages(state, false); }
void BM_HostDisparityOnly(benchmark::State& state) { host_stages(state, true); }
BENCHMARK(BM_HostLevelAndDisparity)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HostDisparityOnly)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace threefold

BENCHMARK_MAIN();
