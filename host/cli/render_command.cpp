// threefold render: disparity events as PNG frames, one per time window, with a legend; or, with
// --levels, the level frames of both cameras from a recording.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <system_error>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/progress_line.hpp"
#include "cli/stereo_options.hpp"
#include "render/disparity_frames.hpp"
#include "render/level_frames.hpp"
#include "stereo/disparity_io.hpp"
#include "stereo/software_pipeline.hpp"
#include "stereo/stereo_recording.hpp"

namespace threefold::cli {
namespace {

struct RenderArgs {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path output_dir;
  int64_t window_us = 10'000;
  ReadOptions read;  // --sensor for disparity files; all of them for --levels' recording
  bool levels = false;
  int max_level = 0;  // 0: the 99th percentile of |level|
  int max_disparity = NUM_DISPARITIES - 1;
  int scale = 0;  // 0: the smallest that makes frames at least min_width_px wide
  size_t max_frames = 1000;
};

constexpr int min_width_px = 320;

std::pair<int, int> sensor_size(const RenderArgs& args, std::span<const DisparityEvent> events) {
  if (args.read.width && args.read.height) return {*args.read.width, *args.read.height};
  if (const auto from_header = disparity_file_sensor_size(args.inputs.front())) return *from_header;
  // CSV has no header: the coordinate range is the best guess, and says so.
  int width = 1, height = 1;
  for (const DisparityEvent& e : events) {
    width = std::max(width, int{e.x} + 1);
    height = std::max(height, int{e.y} + 1);
  }
  fmt::print(stderr,
             "{}: no sensor size in the file; using the events' coordinate range, {}x{} "
             "(give --sensor WxH for the real one)\n",
             args.inputs.front().string(), width, height);
  return {width, height};
}

// An output that cannot be written is an error before any work.
void make_output_folder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder))
    throw std::runtime_error(fmt::format("{}: cannot create the output folder: {}", folder.string(),
                                         error ? error.message() : "not a folder"));
}

void refuse_too_many_frames(size_t frames, const RenderArgs& args, const char* what) {
  if (frames > args.max_frames)
    throw CLI::ValidationError(
        "--max-frames", fmt::format("the {} span {} windows of {} us, more than --max-frames "
                                    "{}: give a longer --every or a larger --max-frames",
                                    what, with_commas(frames),
                                    with_commas(uint64_t(args.window_us)), args.max_frames));
}

// The scale that makes a frame at least min_width_px wide, unless --scale gives one.
int pixel_scale(const RenderArgs& args, int width) {
  return args.scale > 0 ? args.scale : std::max(1, (min_width_px + width - 1) / width);
}

// Frames written as they come, with their index; none of them stays when the run fails.
class FrameWriter {
 public:
  FrameWriter(const std::filesystem::path& folder, std::string prefix, const char* count_column,
              size_t frames)
      : folder_(folder),
        prefix_(std::move(prefix)),
        index_path_(folder / "frames.csv"),
        index_(index_path_),
        progress_("frames", frames) {
    if (!index_) throw std::runtime_error(fmt::format("{}: cannot write", index_path_.string()));
    created_.add(index_path_);
    index_ << "file,t_begin_us,t_end_us," << count_column << "\n";
  }
  void write(const FrameInfo& frame, const RgbImage& image) {
    const std::string name = fmt::format("{}_{:06}.png", prefix_, frame.index);
    created_.add(folder_ / name);
    write_png(folder_ / name, image);
    index_ << fmt::format("{},{},{},{}\n", name, frame.begin_us, frame.end_us, frame.events);
    width_ = image.width();
    height_ = image.height();
    progress_.update(frame.index + 1);
  }
  void finish() {
    progress_.clear();
    index_.close();
    if (!index_) throw std::runtime_error(fmt::format("{}: write failed", index_path_.string()));
    created_.commit();
  }
  const std::filesystem::path& index_path() const { return index_path_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  std::filesystem::path folder_;
  std::string prefix_;
  std::filesystem::path index_path_;
  std::ofstream index_;
  CreatedFiles created_;
  ProgressLine progress_;
  int width_ = 0, height_ = 0;
};

// The level events of the software reference's level producer, with their times made
// non-decreasing (an aggregate may be emitted after a younger one: it counts in the window of
// the newest time seen so far). The reference also matches disparities, which are dropped: it
// has no aggregation-only mode, and a second copy of its canonical order would drift from it.
std::vector<PixelEvent> reference_levels(const StereoRecording& recording,
                                         const StereoParams& params) {
  SoftwarePipeline pipeline(params);
  std::vector<PixelEvent> aggregated;
  pipeline.record_aggregated(&aggregated);
  std::vector<DisparityEvent> disparities;
  pipeline.push(recording.events, disparities);
  pipeline.finish(disparities);
  LevelProducer producer(params.width, params.height);
  std::vector<PixelEvent> levels;
  levels.reserve(aggregated.size());
  int64_t newest_us = aggregated.empty() ? 0 : aggregated.front().t_us;
  for (const PixelEvent& a : aggregated) {
    PixelEvent level = producer.push(a);
    newest_us = std::max(newest_us, level.t_us);
    level.t_us = newest_us;
    levels.push_back(level);
  }
  return levels;
}

int percentile_99_of_magnitudes(const std::vector<PixelEvent>& levels) {
  std::vector<int32_t> magnitudes;
  for (const PixelEvent& e : levels)
    if (e.value != 0) magnitudes.push_back(std::abs(e.value));
  if (magnitudes.empty()) return 1;
  const auto at = magnitudes.begin() + std::ptrdiff_t(magnitudes.size() * 99 / 100);
  std::nth_element(magnitudes.begin(), at, magnitudes.end());
  return std::max(1, int(*at));
}

void run_render_levels(RenderArgs& args) {
  make_output_folder(args.output_dir);
  if (args.inputs.size() == 2) check_distinct_cameras(args.inputs);
  const StereoRecording recording = load_stereo_recording(args.inputs, args.read);
  report_reading(recording.reads);
  StereoParams params;
  adopt_sensor_size(recording.sensor_size(), params);
  const std::vector<PixelEvent> levels = reference_levels(recording, params);
  if (levels.empty())
    throw std::runtime_error(fmt::format("{}: no level events (no events were aggregated)",
                                         args.inputs.front().string()));
  const size_t frames = level_frame_count(levels, args.window_us);
  refuse_too_many_frames(frames, args, "level events");
  LevelFrameOptions options;
  options.window_us = args.window_us;
  options.width = params.width;
  options.height = params.height;
  options.max_level = args.max_level > 0 ? args.max_level : percentile_99_of_magnitudes(levels);
  options.scale = pixel_scale(args, params.width);
  FrameWriter writer(args.output_dir, "levels", "level_events", frames);
  render_level_frames(levels, options, [&](const FrameInfo& frame, const RgbImage& image) {
    writer.write(frame, image);
  });
  writer.finish();
  fmt::print("{} input events: {} level events of the software reference ({}x{} sensor)\n",
             with_commas(recording.events.size()), with_commas(levels.size()), params.width,
             params.height);
  fmt::print(
      "wrote {} level frames of {} us to {} ({}x{} px: left camera, right camera), index {}\n",
      with_commas(frames), with_commas(uint64_t(args.window_us)), args.output_dir.string(),
      writer.width(), writer.height(), writer.index_path().string());
  fmt::print(
      "colour map: level 0 black, positive orange to yellow-white at +{}, negative blue to "
      "cyan-white at -{}{}\n",
      options.max_level, options.max_level,
      args.max_level > 0 ? "" : " (the 99th percentile of |level|; --max-level sets it)");
}

void run_render(RenderArgs& args) {
  if (args.levels) return run_render_levels(args);
  if (args.inputs.size() != 1)
    throw CLI::ValidationError("input", "give one file of disparity events (two: with --levels)");
  make_output_folder(args.output_dir);
  const std::filesystem::path& input = args.inputs.front();
  const std::vector<DisparityEvent> events = read_disparity_events(input);
  if (events.empty())
    throw std::runtime_error(fmt::format("{}: no disparity events", input.string()));
  const auto [width, height] = sensor_size(args, events);
  int max_disparity = args.max_disparity;
  for (const DisparityEvent& e : events) max_disparity = std::max(max_disparity, int{e.disparity});
  if (max_disparity > args.max_disparity)
    fmt::print(stderr,
               "{}: disparities up to {}, above --max-disparity {}: the colour map spans 0 .. {}\n",
               input.string(), max_disparity, args.max_disparity, max_disparity);
  const size_t frames = frame_count(events, args.window_us);
  refuse_too_many_frames(frames, args, "events");

  FrameOptions options;
  options.window_us = args.window_us;
  options.width = width;
  options.height = height;
  options.max_disparity = max_disparity;
  options.scale = pixel_scale(args, width);
  FrameWriter writer(args.output_dir, "disparity", "disparity_events", frames);
  render_disparity_frames(events, options, [&](const FrameInfo& frame, const RgbImage& image) {
    writer.write(frame, image);
  });
  writer.finish();
  fmt::print("{}: {} disparity events ({}x{} sensor)\n", input.string(), with_commas(events.size()),
             width, height);
  fmt::print("wrote {} frames of {} us to {} ({}x{} px, each pixel {}x{}), index {}\n",
             with_commas(frames), with_commas(uint64_t(args.window_us)), args.output_dir.string(),
             writer.width(), writer.height(), options.scale, options.scale,
             writer.index_path().string());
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
      "With --levels, the input is a recording (LEFT RIGHT, or one stereo file) and the frames\n"
      "(DIR/levels_NNNNNN.png) show the level every pixel of both cameras holds at the end of\n"
      "each window, as the software reference's level producer makes them: 0 black, positive\n"
      "orange to yellow-white, negative blue to cyan-white (--max-level; default the 99th\n"
      "percentile of |level|). The read options (--sensor, --left-camera, ...) read it.\n"
      "Examples:\n"
      "  threefold render out/software.bin -o out/frames\n"
      "  threefold render out/channels.csv --every 50ms --sensor 240x180 -o out/frames\n"
      "  threefold render --levels scene/left.dat scene/right.dat --every 50ms -o out/levels");
  cmd->add_option("inputs", args->inputs,
                  "Disparity events; with --levels, a recording (LEFT RIGHT or one stereo file)")
      ->required()
      ->expected(1, 2)
      ->check(CLI::ExistingFile);
  cmd->add_flag("--levels", args->levels, "Render the recording's level frames instead");
  cmd->add_option("--max-level", args->max_level,
                  "--levels: the |level| drawn at the colour map's ends")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", args->output_dir, "Folder for the frames (created)")->required();
  cmd->add_option_function<std::string>(
         "--every",
         [args](const std::string& text) { args->window_us = parse_duration_us(text, "--every"); },
         "Window of each frame, e.g. 10ms (the default), 500us, 0.1s")
      ->type_name("DURATION");
  add_read_options(*cmd, args->read);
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
