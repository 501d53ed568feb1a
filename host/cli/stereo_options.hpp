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
// LEFT and RIGHT naming one file is a mistake, not a stereo pair: throws before anything runs.
void check_distinct_cameras(const std::vector<std::filesystem::path>& inputs);
// Disparity needs both cameras: throws when one of them had no events (naming the file, and
// --left-camera for a camera-column file).
void check_both_cameras(const std::array<uint64_t, 2>& events_per_camera,
                        const std::vector<std::filesystem::path>& inputs,
                        const ReadOptions& options);
void check_both_cameras(const StereoRecording& recording,
                        const std::vector<std::filesystem::path>& inputs,
                        const ReadOptions& options);
// The sensor size of the recording into params; prints where it came from when not a header.
void adopt_sensor_size(const SensorSize& size, StereoParams& params);

}  // namespace threefold::cli
