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

}  // namespace
}  // namespace threefold

BENCHMARK_MAIN();
