#include "cli/stereo_options.hpp"

#include <fmt/format.h>

namespace threefold::cli {

void add_stereo_options(CLI::App& command, StereoParams& params) {
  command.add_option("--deadline-us", params.deadline_us,
                     "A pixel expires when its newest event is older than t - deadline")
      ->default_val(params.deadline_us)
      ->check(CLI::PositiveNumber);
  command.add_option("--block-radius", params.block_radius, "SAD window radius B (window 2B+1)")
      ->default_val(params.block_radius)
      ->check(CLI::Range(0, 16));
  command.add_option("--disparities", params.disparities, "Number of disparity candidates D")
      ->default_val(params.disparities)
      ->check(CLI::Range(1, 256));
}

void adopt_sensor_size(const StereoRecording& recording, StereoParams& params) {
  params.width = recording.width;
  params.height = recording.height;
  if (recording.size_source == "coordinate range")
    fmt::print(stderr, "note: sensor size {}x{} from the coordinate range (no geometry in the input; "
                       "pass --sensor WxH)\n", params.width, params.height);
}

}  // namespace threefold::cli
