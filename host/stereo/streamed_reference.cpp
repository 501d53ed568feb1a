#include "stereo/streamed_reference.hpp"

#include <chrono>

namespace threefold {

StreamedReferenceRun run_reference_streamed(StereoSource& source, const StereoParams& params,
                                            const DisparitySink& sink,
                                            const StreamProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  SoftwarePipeline pipeline(params);
  EventChunk chunk;
  std::vector<DisparityEvent> disparities;
  while (source.read(chunk)) {
    disparities.clear();
    pipeline.push(chunk.events, disparities);
    sink(disparities);
    if (progress) progress(pipeline.counts().input_events);
  }
  disparities.clear();
  pipeline.finish(disparities);
  sink(disparities);
  StreamedReferenceRun run;
  run.counts = pipeline.counts();
  run.accounting = pipeline.accounting();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace threefold
