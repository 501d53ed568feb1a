// threefold sim: the stereo scene simulator with ground truth.
#include <fmt/format.h>

#include <unistd.h>
#include <filesystem>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "sim/event_simulator.hpp"

namespace threefold::cli {
namespace {

struct SimArgs {
  SimConfig config;
  std::filesystem::path output_dir = "scene";
  std::string layout = "legacy";
  bool quiet = false;
};

void run_sim(const SimArgs& args) {
  std::filesystem::create_directories(args.output_dir);
  const bool show_progress = !args.quiet && isatty(STDERR_FILENO);
  const auto result = simulate(args.config, [&](double fraction) {
    if (show_progress) fmt::print(stderr, "\rsimulating {:3.0f}%", fraction * 100);
  });
  if (show_progress) fmt::print(stderr, "\r               \r");
  const SimOutputPaths paths{args.output_dir / "left.dat", args.output_dir / "right.dat",
                             args.output_dir / "truth.txt"};
  write_simulation(result, args.config, paths,
                   args.layout == "cd" ? StreamFormat::dat_cd : StreamFormat::dat_legacy);
  if (args.quiet) return;
  for (Camera camera : {Camera::left, Camera::right}) {
    const SimulatedCamera& cam = result.cameras[size_t(camera)];
    fmt::print("{:<5} {:>9} events ({} noise, {} dropped by the readout limit, {} refractory)\n",
               camera_name(camera), with_commas(cam.events.size()), with_commas(cam.noise_events),
               with_commas(cam.dropped_by_readout), with_commas(cam.suppressed_by_refractory));
  }
  fmt::print("wrote {}, {} ({} DAT layout) and {} (t x y p camera disparity)\n",
             paths.left.string(), paths.right.string(), args.layout, paths.truth.string());
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  SimConfig& c = args->config;
  CLI::App* cmd = app.add_subcommand(
      "sim",
      "Simulate a rectified stereo pair of event cameras looking at a textured square jumping\n"
      "towards them (disparity ~14 -> 29 px at 320x240) in front of static bars and a plain\n"
      "background. Writes DIR/left.dat, DIR/right.dat and DIR/truth.txt, the ground-truth\n"
      "disparity of every event (d = f*b/Z). The same --seed gives byte-identical files.\n"
      "Examples:\n"
      "  threefold sim -o scene\n"
      "  threefold sim -o bursty --seed-frames          # the seed's DVSSimulator behaviour\n"
      "  threefold sim -o noisy --noise-hz 2 --jitter-us 50 --readout-limit 2e6");
  cmd->add_option("-o,--output", args->output_dir, "Output folder")->default_str("scene");
  cmd->add_option("--width", c.width, "Image width (px)")
      ->default_val(c.width)
      ->check(CLI::Range(8, 16383));
  cmd->add_option("--height", c.height, "Image height (px)")
      ->default_val(c.height)
      ->check(CLI::Range(8, 16383));
  cmd->add_option("--focal-px", c.focal_px, "Focal length (px)")
      ->default_val(c.focal_px)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--baseline", c.baseline, "Baseline (scene units)")
      ->default_val(c.baseline)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--duration", c.duration_s, "Duration (s)")
      ->default_val(c.duration_s)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--step-us", c.step_us, "Time step (us); event times are interpolated inside it")
      ->default_val(c.step_us)
      ->check(CLI::Range(1.0, 100.0));
  cmd->add_option("--contrast", c.contrast_threshold,
                  "Contrast threshold (log or linear intensity)")
      ->default_val(c.contrast_threshold)
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--linear{false},!--log", c.log_intensity, "Linear instead of log intensity");
  cmd->add_option("--noise-hz", c.noise_hz_per_pixel, "Background noise rate per pixel (Hz)")
      ->default_val(c.noise_hz_per_pixel)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--jitter-us", c.jitter_us, "Timestamp jitter, Gaussian sigma (us)")
      ->default_val(c.jitter_us)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--refractory-us", c.refractory_us, "Refractory period per pixel (us)")
      ->default_val(c.refractory_us)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--readout-limit", c.readout_limit_ev_per_s,
                  "Readout limit per camera (events/s, per 1 ms window); excess events are dropped "
                  "(0 = none)")
      ->default_val(c.readout_limit_ev_per_s)
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--seed-frames", c.seed_frames,
                "The seed's behaviour: 1 kHz frames, 8-bit grey levels, a step of n * threshold "
                "becomes n identical events with the frame's timestamp");
  cmd->add_option("--frame-rate", c.frame_rate_hz, "Frame rate for --seed-frames (Hz)")
      ->default_val(c.frame_rate_hz)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--grey-threshold", c.grey_threshold,
                  "Grey-level step per event for --seed-frames")
      ->default_val(c.grey_threshold)
      ->check(CLI::Range(1, 255));
  cmd->add_option("--seed", c.seed, "Random seed (noise, jitter, textures)")->default_val(c.seed);
  cmd->add_option("--dat-layout", args->layout,
                  "DAT layout of the written files: legacy (the seed's) or cd")
      ->check(CLI::IsMember({"legacy", "cd"}))
      ->default_str("legacy");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing");
  cmd->callback([args] {
    if (args->layout == "legacy" && (args->config.width > 512 || args->config.height > 256))
      throw CLI::ValidationError("--dat-layout",
                                 "the legacy layout holds at most 512x256; use --dat-layout cd");
    run_sim(*args);
  });
}

}  // namespace threefold::cli
