#pragma once
// The software reference over a stereo source read chunk by chunk: disparity events go to a sink
// as they come, so memory is bounded by one chunk and the frames, whatever the stream's length.
#include <functional>
#include <span>

#include "io/stereo_source.hpp"
#include "stereo/software_pipeline.hpp"

namespace threefold {

struct StreamedReferenceRun {
  StageCounts counts;
  StageAccounting accounting;
  double wall_s = 0;
};

using DisparitySink = std::function<void(std::span<const DisparityEvent>)>;
// Called after each chunk with the input events read so far.
using StreamProgress = std::function<void(uint64_t input_events)>;

StreamedReferenceRun run_reference_streamed(StereoSource& source, const StereoParams& params,
                                            const DisparitySink& sink,
                                            const StreamProgress& progress = {});

}  // namespace threefold
