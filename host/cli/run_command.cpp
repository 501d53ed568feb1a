// threefold run: one design on one build over a stereo recording; writes disparity events.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/stereo_options.hpp"
#include "stereo/disparity_io.hpp"
#include "stereo/software_pipeline.hpp"

namespace threefold::cli {
namespace {

struct RunArgs {
  std::vector<std::filesystem::path> inputs;
  std::string design = "software";
  std::filesystem::path output;
  StereoParams params;
  ReadOptions read;
  bool json = false;
};

void run(const RunArgs& args) {
  const auto recording = load_stereo_recording(args.inputs, args.read);
  StereoParams params = args.params;
  adopt_sensor_size(recording, params);

  std::vector<DisparityEvent> disparities;
  const auto start = std::chrono::steady_clock::now();
  SoftwarePipeline pipeline(params);
  pipeline.push(recording.events, disparities);
  pipeline.finish(disparities);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const StageCounts& counts = pipeline.counts();

  if (!args.output.empty()) {
    auto base = args.output;
    base.replace_extension();
    if (base.has_parent_path()) std::filesystem::create_directories(base.parent_path());
    write_disparity_binary(base.string() + ".bin", disparities, params.width, params.height);
    write_disparity_csv(base.string() + ".csv", disparities);
    fmt::print("wrote {}.bin and {}.csv\n", base.string(), base.string());
  }
  fmt::print("design {} ({}x{}, deadline {} us, B = {}, D = {})\n", args.design, params.width,
             params.height, params.deadline_us, params.block_radius, params.disparities);
  fmt::print("  input events       {} (left {}, right {})\n", with_commas(counts.input_events),
             with_commas(counts.input_per_camera[0]), with_commas(counts.input_per_camera[1]));
  fmt::print("  aggregated events  {}\n", with_commas(counts.aggregated_events));
  fmt::print("  disparity events   {}\n", with_commas(counts.disparity_events));
  fmt::print("  wall time          {:.3f} ms\n", wall_s * 1e3);
  fmt::print("  display rate       {} (disparity events per second of wall time)\n",
             format_rate(double(counts.disparity_events) / wall_s));
  fmt::print("  input rate         {}\n", format_rate(double(counts.input_events) / wall_s));
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a design over a stereo recording and write its disparity events (OUT.bin, OUT.csv).\n"
      "Input: LEFT RIGHT, or one file with a camera column.\n"
      "Examples:\n"
      "  threefold run --design software scene/left.dat scene/right.dat -o out/software\n"
      "  threefold run --left-camera 1 --sensor 128x128 nstlogo_disp12-8-3.stereo.txt -o out/nst");
  cmd->add_option("inputs", args->inputs, "LEFT RIGHT, or one stereo file")
      ->required()->expected(1, 2)->check(CLI::ExistingFile);
  cmd->add_option("--design", args->design, "Design to run")
      ->check(CLI::IsMember({"software"}))->default_str("software");
  cmd->add_option("-o,--output", args->output, "Write disparity events to OUT.bin and OUT.csv");
  add_stereo_options(*cmd, args->params);
  add_read_options(*cmd, args->read);
  cmd->callback([args] { run(*args); });
}

}  // namespace threefold::cli
