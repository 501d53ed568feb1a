// threefold render: disparity events as PNG frames, one per time window, with a legend.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <system_error>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/progress_line.hpp"
#include "render/disparity_frames.hpp"
#include "stereo/disparity_io.hpp"

namespace threefold::cli {
namespace {

struct RenderArgs {
  std::filesystem::path input, output_dir;
  int64_t window_us = 10'000;
  std::optional<std::string> sensor;
  int max_disparity = NUM_DISPARITIES - 1;
  int scale = 0;  // 0: the smallest that makes frames at least min_width_px wide
  size_t max_frames = 1000;
};

constexpr int min_width_px = 320;

std::pair<int, int> sensor_size(const RenderArgs& args, std::span<const DisparityEvent> events) {
  if (args.sensor) return parse_sensor_size(*args.sensor);
  if (const auto from_header = disparity_file_sensor_size(args.input)) return *from_header;
  // CSV has no header: the coordinate range is the best guess, and says so.
  int width = 1, height = 1;
  for (const DisparityEvent& e : events) {
    width = std::max(width, int{e.x} + 1);
    height = std::max(height, int{e.y} + 1);
  }
  fmt::print(stderr,
             "{}: no sensor size in the file; using the events' coordinate range, {}x{} "
             "(give --sensor WxH for the real one)\n",
             args.input.string(), width, height);
  return {width, height};
}

void run_render(const RenderArgs& args) {
  // An output that cannot be written is an error before any work.
  std::error_code error;
  std::filesystem::create_directories(args.output_dir, error);
  if (error || !std::filesystem::is_directory(args.output_dir))
    throw std::runtime_error(fmt::format("{}: cannot create the output folder: {}",
                                         args.output_dir.string(),
                                         error ? error.message() : "not a folder"));
  const std::vector<DisparityEvent> events = read_disparity_events(args.input);
  if (events.empty())
    throw std::runtime_error(fmt::format("{}: no disparity events", args.input.string()));
  const auto [width, height] = sensor_size(args, events);
  int max_disparity = args.max_disparity;
  for (const DisparityEvent& e : events) max_disparity = std::max(max_disparity, int{e.disparity});
  if (max_disparity > args.max_disparity)
    fmt::print(stderr,
               "{}: disparities up to {}, above --max-disparity {}: the colour map spans 0 .. {}\n",
               args.input.string(), max_disparity, args.max_disparity, max_disparity);
  const size_t frames = frame_count(events, args.window_us);
  if (frames > args.max_frames)
    throw CLI::ValidationError(
        "--max-frames",
        fmt::format("the events span {} windows of {} us, more than --max-frames "
                    "{}: give a longer --every or a larger --max-frames",
                    with_commas(frames), with_commas(uint64_t(args.window_us)), args.max_frames));

  FrameOptions options;
  options.window_us = args.window_us;
  options.width = width;
  options.height = height;
  options.max_disparity = max_disparity;
  options.scale = args.scale > 0 ? args.scale : std::max(1, (min_width_px + width - 1) / width);
  const std::filesystem::path index_path = args.output_dir / "frames.csv";
  std::ofstream index(index_path);
  if (!index) throw std::runtime_error(fmt::format("{}: cannot write", index_path.string()));
  CreatedFiles created;
  created.add(index_path);
  index << "file,t_begin_us,t_end_us,disparity_events\n";
  ProgressLine progress("frames", frames);
  int image_width = 0, image_height = 0;
  render_disparity_frames(events, options, [&](const FrameInfo& frame, const RgbImage& image) {
    const std::string name = fmt::format("disparity_{:06}.png", frame.index);
    created.add(args.output_dir / name);
    write_png(args.output_dir / name, image);
    index << fmt::format("{},{},{},{}\n", name, frame.begin_us, frame.end_us, frame.events);
    image_width = image.width();
    image_height = image.height();
    progress.update(frame.index + 1);
  });
  progress.clear();
  index.close();
  if (!index) throw std::runtime_error(fmt::format("{}: write failed", index_path.string()));
  created.commit();
  fmt::print("{}: {} disparity events ({}x{} sensor)\n", args.input.string(),
             with_commas(events.size()), width, height);
  fmt::print("wrote {} frames of {} us to {} ({}x{} px, each pixel {}x{}), index {}\n",
             with_commas(frames), with_commas(uint64_t(args.window_us)), args.output_dir.string(),
             image_width, image_height, options.scale, options.scale, index_path.string());
  fmt::print("colour map: d = 0 dark blue, cyan, green, yellow, d = {} red; black: no event\n",
             max_disparity);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render disparity events (OUT.bin or OUT.csv of `threefold run`) as PNG frames: each\n"
      "frame shows the newest disparity event of its time window at every pixel, coloured from\n"
      "d = 0 (far, dark blue) through cyan, green and yellow to the largest disparity (near,\n"
      "red); black where no event fell. The colour bar under each frame is the legend.\n"
      "Windows start at multiples of --every; empty windows are frames too, so frame N starts\n"
      "N windows after the first. DIR/frames.csv lists each frame's window and event count.\n"
      "Examples:\n"
      "  threefold render out/software.bin -o out/frames\n"
      "  threefold render out/channels.csv --every 50ms --sensor 240x180 -o out/frames");
  cmd->add_option("input", args->input, "Disparity events")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output_dir, "Folder for the frames (created)")->required();
  cmd->add_option_function<std::string>(
         "--every",
         [args](const std::string& text) { args->window_us = parse_duration_us(text, "--every"); },
         "Window of each frame, e.g. 10ms (the default), 500us, 0.1s")
      ->type_name("DURATION");
  cmd->add_option("--sensor", args->sensor,
                  "Sensor size WxH (default: the binary file's header; CSV: the coordinate range)");
  cmd->add_option("--max-disparity", args->max_disparity,
                  "The disparity drawn red (larger ones found in the file raise it)")
      ->default_val(NUM_DISPARITIES - 1)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scale", args->scale,
                  "Pixels per sensor pixel (default: the smallest making frames >= 320 px wide)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-frames", args->max_frames, "Refuse to write more frames than this")
      ->default_val(1000)
      ->check(CLI::PositiveNumber);
  cmd->callback([args] { run_render(*args); });
}

}  // namespace threefold::cli
