#pragma once
// The algorithm's parameters as command-line options (defaults from
// kernels/stereo/stereo_config.h).
#include <CLI/CLI.hpp>

#include "designs/design_runner.hpp"
#include "stereo/stereo_params.hpp"
#include "stereo/stereo_recording.hpp"

namespace threefold::cli {

void add_stereo_options(CLI::App& command, StereoParams& params);
// -D NAME=VALUE (one per -D), --unroll, --ca2p-depth, --packet-events, --pocl-mode.
void add_kernel_options(CLI::App& command, RunSpec& spec);
// The cycle model's options (--board, --board-set, --clock-mhz, --depth, --waves, ...); the
// repeatable ones take one NAME=VALUE per occurrence.
void add_model_options(CLI::App& command, model::ModelOptions& model);
// The sensor size of the recording into params; prints where it came from when not a header.
void adopt_sensor_size(const SensorSize& size, StereoParams& params);

}  // namespace threefold::cli
