#include "cli/stereo_options.hpp"

#include <fmt/format.h>

namespace threefold::cli {

void add_stereo_options(CLI::App& command, StereoParams& params) {
  command
      .add_option("--deadline-us", params.deadline_us,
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

namespace {

// NAME=VALUE of a repeatable option (-D, --depth); a usage error naming the option otherwise.
// `bare_value`: what a bare NAME means (aoc's and cc's `-D NAME` is NAME=1), or nullptr.
std::pair<std::string, std::string> name_and_value(const char* option, const std::string& item,
                                                   const char* expected,
                                                   const char* bare_value = nullptr) {
  const auto eq = item.find('=');
  if (eq == std::string::npos && bare_value && !item.empty() && item[0] != '-')
    return {item, bare_value};
  if (eq == std::string::npos || eq == 0)
    throw CLI::ValidationError(option,
                               std::string("expected ") + expected + ", got '" + item + "'");
  return {item.substr(0, eq), item.substr(eq + 1)};
}

// --board-set NAME=VALUE with VALUE a non-negative number; the profile checks NAME when loaded.
std::string board_assignment_error(const std::string& item) {
  const auto eq = item.find('=');
  double value = -1;
  if (eq == std::string::npos || eq == 0 ||
      !CLI::detail::lexical_cast(item.substr(eq + 1), value) || value < 0)
    return "expected NAME=VALUE with VALUE a non-negative number, got '" + item + "'";
  return {};
}

}  // namespace

// The repeatable options (-D, --board-set, --depth) take exactly one value per occurrence
// (allow_extra_args(false)), as aoc's -D does: a CLI11 vector option otherwise keeps taking
// values up to the next option and swallows the LEFT RIGHT files after it
// (`run -D SCAN_UNROLL=160 left.dat right.dat`). `-D N=V`, `-DN=V` and `--define=N=V` are each one
// value; repeat the option for more.
void add_kernel_options(CLI::App& command, RunSpec& spec) {
  command
      .add_option_function<std::vector<std::string>>(
          "-D,--define",
          [&spec](const std::vector<std::string>& items) {
            for (const auto& item : items) {
              auto [name, value] = name_and_value("-D", item, "NAME or NAME=VALUE", "1");
              spec.config.extra_defines[name] = value;
            }
          },
          "Kernel compile-time parameter NAME=VALUE, or NAME for NAME=1 (as for aoc; repeatable, "
          "one per -D); overrides the options below")
      ->type_name("NAME[=VALUE]")
      ->allow_extra_args(false);
  command
      .add_option("--unroll", spec.config.scan_unroll,
                  "Unroll factor of the deadline scan's x loop (default: the full width)")
      ->check(CLI::NonNegativeNumber);
  command.add_option("--ca2p-depth", spec.config.ca2p_depth, "Declared depth of the ca2p channel")
      ->default_val(spec.config.ca2p_depth)
      ->check(CLI::PositiveNumber);
  command
      .add_option("--packet-events", spec.config.packet_events,
                  "Events per packet the host sends per kernel invocation")
      ->default_val(spec.config.packet_events)
      ->check(CLI::Range(1, 1 << 24));
  const std::map<std::string, PoclMode> modes{{"auto", PoclMode::automatic},
                                              {"concurrent", PoclMode::concurrent},
                                              {"sequential", PoclMode::sequential}};
  command
      .add_option("--pocl-mode", spec.pocl_mode,
                  "PoCL: run channel-connected kernels concurrently (needs one worker thread "
                  "each), sequentially (rings sized for a whole invocation), or auto")
      ->transform(CLI::CheckedTransformer(modes, CLI::ignore_case))
      ->default_str("auto");
}

void add_model_options(CLI::App& command, model::ModelOptions& model) {
  command
      .add_option("--board", model.board,
                  "Cycle model: board/host profile, a name in model/data (board_NAME.json) or a "
                  "path")
      ->default_str(model.board);
  command
      .add_option("--board-set", model.board_overrides,
                  "Cycle model: override a profile figure, e.g. pcie_latency_us=5 (repeatable, "
                  "one per --board-set)")
      ->type_name("NAME=VALUE")
      ->allow_extra_args(false)
      ->check(board_assignment_error);
  command
      .add_option("--clock-mhz", model.clock_mhz,
                  "Cycle model: kernel clock (default: the estimator's fmax)")
      ->check(CLI::PositiveNumber);
  command
      .add_option_function<std::vector<std::string>>(
          "--depth",
          [&model](const std::vector<std::string>& items) {
            const char* expected = "CHANNEL=N with N >= 1";
            for (const auto& item : items) {
              const auto [name, value] = name_and_value("--depth", item, expected);
              int depth = 0;
              if (!CLI::detail::lexical_cast(value, depth) || depth < 1)
                throw CLI::ValidationError(
                    "--depth", std::string("expected ") + expected + ", got '" + item + "'");
              model.depths[name] = depth;
            }
          },
          "Cycle model: run a channel at depth N instead of its declared depth (repeatable, one "
          "per --depth)")
      ->type_name("CHANNEL=N")
      ->allow_extra_args(false);
  command.add_option("--waves", model.waves,
                     "Cycle model: write a waveform (.vcd, or .fst through GTKWave's vcd2fst) of "
                     "channel fills, kernel states and counters, and a GTKWave save file (.gtkw) "
                     "beside it");
  command
      .add_option("--timeline-bin-us", model.timeline_bin_us,
                  "Cycle model: width of the throughput timeline's bins in modelled us (doubled "
                  "as often as a long run needs to keep at most 16,384 bins, so that the timeline "
                  "stays in bounded memory)")
      ->default_val(model.timeline_bin_us)
      ->check(CLI::PositiveNumber);
}

void check_distinct_cameras(const std::vector<std::filesystem::path>& inputs) {
  std::error_code error;
  if (inputs.size() == 2 && std::filesystem::equivalent(inputs[0], inputs[1], error))
    throw std::runtime_error(fmt::format(
        "LEFT and RIGHT are the same file ({}): a stereo pair needs the left camera's file and "
        "the right camera's",
        inputs[0].string()));
}

void check_both_cameras(const std::array<uint64_t, 2>& events_per_camera,
                        const std::vector<std::filesystem::path>& inputs,
                        const ReadOptions& options) {
  for (size_t c = 0; c < 2; ++c) {
    if (events_per_camera[c] > 0) continue;
    const char* camera = c == 0 ? "left" : "right";
    if (inputs.size() == 2)
      throw std::runtime_error(fmt::format("{} ({} camera) has no events: disparity needs both",
                                           inputs[c].string(), camera));
    throw std::runtime_error(fmt::format(
        "{} has no events of the {} camera ({}, --left-camera {}): disparity needs both; is the "
        "camera column right?",
        inputs.empty() ? std::string("the input") : inputs[0].string(), camera,
        c == 0 ? fmt::format("camera id {}", options.left_camera_id)
               : fmt::format("any camera id but {}", options.left_camera_id),
        options.left_camera_id));
  }
}

void check_both_cameras(const StereoRecording& recording,
                        const std::vector<std::filesystem::path>& inputs,
                        const ReadOptions& options) {
  std::array<uint64_t, 2> per_camera{};
  for (const Event& e : recording.events) ++per_camera[e.camera == Camera::left ? 0 : 1];
  check_both_cameras(per_camera, inputs, options);
}

void adopt_sensor_size(const SensorSize& size, StereoParams& params) {
  params.width = size.width;
  params.height = size.height;
  if (size.source == "coordinate range")
    fmt::print(stderr,
               "note: sensor size {}x{} from the coordinate range (no geometry in the input; "
               "pass --sensor WxH)\n",
               params.width, params.height);
}

}  // namespace threefold::cli
