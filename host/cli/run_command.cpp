// threefold run: one design on one build over a stereo recording; writes disparity events.
#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/design_defines.hpp"
#include "cli/progress_line.hpp"
#include "cli/report_option.hpp"
#include "cli/stereo_options.hpp"
#include "cli/testbench_commands.hpp"
#include "cli/zero_disparity_hint.hpp"
#include "cycle/board_profile.hpp"
#include "designs/design_runner.hpp"
#include "designs/streaming_design.hpp"
#include "io/stereo_source.hpp"
#include "model_cycle/deadlock_json.hpp"
#include "stereo/disparity_io.hpp"
#include "stereo/evaluation.hpp"
#include "stereo/stereo_recording.hpp"
#include "stereo/streamed_reference.hpp"

namespace threefold::cli {
namespace {

struct RunArgs {
  std::vector<std::filesystem::path> inputs;
  std::string target = "golden";
  std::filesystem::path output;
  std::filesystem::path timeline_csv, timing_json;
  ReportOptions report;
  RunSpec spec;
  ReadOptions read;
  TestbenchCommand testbench;
};

// OUT, OUT.bin or OUT.csv -> OUT: another suffix is part of the name (res.v2 -> res.v2.bin).
// Called before the run, so a bad -o is an error before any work.
std::filesystem::path output_base(const std::filesystem::path& output) {
  if (output.filename().empty() || std::filesystem::is_directory(output))
    throw CLI::ValidationError(
        "-o", fmt::format("{} is a folder; give the outputs' name, e.g. -o {}", output.string(),
                          (output / "disparities").string()));
  auto base = output;
  if (base.extension() == ".bin" || base.extension() == ".csv") base.replace_extension();
  if (base.has_parent_path()) std::filesystem::create_directories(base.parent_path());
  return base;
}

void print_design_line(const RunArgs& args, const std::string& target) {
  const StereoParams& params = args.spec.config.params;
  fmt::print("design {}{} ({}x{}, deadline {} us, B = {}, D = {})\n", args.spec.design,
             target.empty() ? "" : " on " + target, params.width, params.height, params.deadline_us,
             params.block_radius, params.disparities);
}

void print_stage_accounting(const StageAccounting& a) {
  fmt::print("  stage accounting   in = out + merged + held{}\n",
             a.balanced() ? "" : "   DOES NOT BALANCE (a bug in threefold: please report it)");
  for (size_t c = 0; c < 2; ++c) {
    const AggregationCounts& g = a.aggregation[c];
    fmt::print(
        "    aggregation {:<5}  {} = {} out ({} expired, {} flushed at the end) + {} merged into "
        "an occupied pixel + {} held\n",
        c == 0 ? "left" : "right", with_commas(g.in_events),
        with_commas(g.expired_pixels + g.flushed_pixels), with_commas(g.expired_pixels),
        with_commas(g.flushed_pixels), with_commas(g.merged_events), with_commas(g.held_pixels));
  }
  fmt::print("    levels             {} = {} out\n", with_commas(a.aggregated_events()),
             with_commas(a.level_events));
  fmt::print(
      "    disparity          {} = {} out (one per left event) + {} right events (they update "
      "the right frame)\n",
      with_commas(a.disparity_in_events), with_commas(a.disparity_out_events),
      with_commas(a.right_frame_updates));
}

// A design's run accounts for what the host sees: each camera's events in and what the device
// returned of them (the rest merged into occupied pixels on the device, none held after the last
// packet's flush), then the host's disparity stage.
void print_device_accounting(const DesignRun& r) {
  const auto& in = r.counts.input_per_camera;
  const auto& out = r.device_events_per_camera;
  const uint64_t left_out = out[0], right_out = out[1];
  const bool balanced = out[0] <= in[0] && out[1] <= in[1] && r.counts.disparity_events == left_out;
  fmt::print("  stage accounting   in = out + merged{}\n",
             balanced ? "" : "   DOES NOT BALANCE (a bug in threefold: please report it)");
  const char* what = r.device_stage == "levels" ? "level" : "aggregated";
  for (size_t c = 0; c < 2; ++c)
    fmt::print("    device {:<5}       {} = {} out ({} events) + {} merged on the device\n",
               c == 0 ? "left" : "right", with_commas(in[c]), with_commas(out[c]), what,
               with_commas(in[c] >= out[c] ? in[c] - out[c] : 0));
  fmt::print(
      "    disparity          {} = {} out (one per left event) + {} right events (they update "
      "the right frame)\n",
      with_commas(left_out + right_out), with_commas(r.counts.disparity_events),
      with_commas(right_out));
}

// OUT.bin and OUT.csv (none for an empty base), written as a run goes; a run that fails before
// finish() leaves no output behind.
class StreamedOutput {
 public:
  StreamedOutput(std::string base, const StereoParams& params) : base_(std::move(base)) {
    if (base_.empty()) return;
    writer_.emplace(base_ + ".bin", base_ + ".csv", params.width, params.height);
    created_.add(base_ + ".bin");
    created_.add(base_ + ".csv");
  }
  void write(std::span<const DisparityEvent> events) {
    count_disparities(events_per_disparity_, events);
    if (writer_) writer_->write(events);
  }
  // Returns whether d = 0 dominated the disparities (and was warned about).
  bool finish() {
    const bool zero_dominated = warn_if_zero_disparity_dominates(events_per_disparity_);
    if (writer_) {
      writer_->close();
      created_.commit();
      fmt::print("wrote {}.bin and {}.csv\n", base_, base_);
    }
    return zero_dominated;
  }

 private:
  std::string base_;
  std::optional<DisparityWriter> writer_;
  CreatedFiles created_;
  std::vector<uint64_t> events_per_disparity_;
};

// The software reference streams: chunks in, disparity events written as they come, so a stream
// of any length runs in the memory of its frames.
void run_software_streamed(RunArgs& args) {
  StereoParams& params = args.spec.config.params;
  const std::string base = args.output.empty() ? "" : output_base(args.output).string();
  check_distinct_cameras(args.inputs);
  adopt_sensor_size(stereo_sensor_size(args.inputs, args.read), params);
  auto source = StereoSource::open(args.inputs, args.read);
  StreamedOutput output(base, params);
  ProgressLine progress("events");
  const StreamedReferenceRun r = run_reference_streamed(
      source, params, [&](std::span<const DisparityEvent> events) { output.write(events); },
      [&](uint64_t input_events) { progress.update(input_events); });
  progress.clear();
  check_both_cameras(r.counts.input_per_camera, args.inputs, args.read);
  output.finish();
  for (const EventReader* reader : source.readers()) report_reading(reader->summary());
  print_design_line(args, "");
  fmt::print(
      "  ran as             software reference on the CPU, streamed in chunks of {} events\n",
      with_commas(EventReader::default_chunk_events));
  fmt::print("  input events       {} (left {}, right {})\n", with_commas(r.counts.input_events),
             with_commas(r.counts.input_per_camera[0]), with_commas(r.counts.input_per_camera[1]));
  fmt::print("  aggregated events  {}\n", with_commas(r.counts.aggregated_events));
  fmt::print("  disparity events   {}\n", with_commas(r.counts.disparity_events));
  print_stage_accounting(r.accounting);
  fmt::print("  wall time          {:.3f} ms\n", r.wall_s * 1e3);
  fmt::print("  simulator speed    {} (input events per wall second)\n",
             format_rate(double(r.counts.input_events) / r.wall_s));
  fmt::print("  peak memory        {:.1f} MiB (maximum resident set of this process)\n",
             peak_resident_mib());
  if (!args.report.path.empty()) {
    // The CPU reference has no kernels: no estimate, graph or timing, only what it did.
    nlohmann::json document =
        seed_design_report("run", "threefold run: the software reference", {"software"}, {});
    add_summary(document, "design", "software (the CPU reference)");
    add_summary(document, "recording", joined_paths(args.inputs));
    add_summary(
        document, "events",
        fmt::format("{} in, {} aggregated, {} disparity", with_commas(r.counts.input_events),
                    with_commas(r.counts.aggregated_events),
                    with_commas(r.counts.disparity_events)));
    add_summary(document, "speed",
                format_rate(double(r.counts.input_events) / r.wall_s) +
                    " input events per wall second on this machine");
    document["verdict"] = {{"text", "ran to the end"}, {"ok", true}};
    write_report(args.report, document);
  }
}

// The streaming design against the board's limits for this stream, where its time goes, and
// whether its estimate fits the device.
void print_streaming_limits(const RunArgs& args, const model::TimingReport& timing) {
  const model::DesignEstimate estimate = estimate_streaming_design(args.spec.config.defines());
  model::BoardProfile board = model::BoardProfile::load(args.spec.model.board);
  for (const std::string& assignment : args.spec.model.board_overrides)
    board.override_with(assignment);
  const double rate = double(timing.input_events) / timing.modelled_s();
  const double event_bytes = 16;
  const double per_cycle = timing.clock_mhz * 1e6;
  const double pcie = board["pcie_bandwidth_gbytes_per_s"] * 1e9 / event_bytes;
  const double host_pipe = 1e9 / board["host_pipe_ns_per_word"];
  fmt::print("limits of the board for this stream (board {})\n", board.name);
  const auto limit = [&](const std::string& what, double events_per_s) {
    fmt::print("  {:<48} {:>12}   the design runs at {:.1f}% of it\n", what,
               format_rate(events_per_s), 100 * rate / events_per_s);
  };
  limit(fmt::format("one input event per cycle at {:.1f} MHz", timing.clock_mhz), per_cycle);
  limit(fmt::format("PCIe, 16-byte events at {:.1f} GB/s", board["pcie_bandwidth_gbytes_per_s"]),
        pcie);
  limit(fmt::format("host pipe, {:.0f} ns per 16-byte word (the model's)",
                    board["host_pipe_ns_per_word"]),
        host_pipe);
  if (const Bottleneck b = find_bottleneck(timing, estimate); b.kernel && b.loop)
    fmt::print(
        "  bottleneck: {} ({:.1f}% busy), its loop at {} with II {} ({}), {:.2f} "
        "cycles per input event\n",
        b.kernel->name, 100.0 * double(b.kernel->busy_cycles) / double(timing.total_cycles),
        b.loop->location, b.loop->ii, b.loop->ii_reason,
        double(b.kernel->busy_cycles) / double(timing.input_events));
  const double alms = estimate.total.alms / estimate.device.alms;
  const double m20k = estimate.total.m20k_blocks / estimate.device.m20k_blocks;
  fmt::print(
      "  estimate: {:.1f}% of the ALMs and {:.1f}% of the M20K blocks of the {}, board "
      "infrastructure included ({} the 70% bar), fmax {:.0f} MHz\n",
      100 * alms, 100 * m20k, estimate.device.name, alms <= 0.7 && m20k <= 0.7 ? "within" : "OVER",
      estimate.fmax_mhz);
}

void run(RunArgs& args) {
  if (!args.testbench.testbench.empty()) {
    if (!args.inputs.empty())
      throw CLI::ValidationError("--testbench", "give a testbench file or LEFT RIGHT, not both");
    args.testbench.targets = {args.target};
    args.testbench.report = args.report;
    run_testbench_command(args.testbench, false);
    return;
  }
  if (args.inputs.empty())
    throw CLI::ValidationError("inputs", "give LEFT RIGHT (or one stereo file), or --testbench TB");
  if (args.spec.design == "software") {
    run_software_streamed(args);
    return;
  }
  const std::string base = args.output.empty() ? "" : output_base(args.output).string();
  warn_unused_design_defines(args.spec.config.extra_defines);
  check_distinct_cameras(args.inputs);
  StereoParams& params = args.spec.config.params;
  adopt_sensor_size(stereo_sensor_size(args.inputs, args.read), params);
  args.spec.target = *parse_target(args.target);
  // A first pass over the stream checks that it fits the kernels' device time and that both
  // cameras have events, so a stream that cannot run is refused before anything runs; the run
  // then reads it again as it goes, and writes as it goes, in bounded memory.
  DeviceTimeWindow window(params.deadline_us);
  std::array<uint64_t, 2> events_per_camera{};
  {
    auto first_pass = StereoSource::open(args.inputs, args.read);
    for (EventChunk chunk; first_pass.read(chunk);)
      for (const Event& e : chunk.events) {
        window.check(e);
        ++events_per_camera[static_cast<size_t>(e.camera)];
      }
  }
  check_both_cameras(events_per_camera, args.inputs, args.read);
  auto source = StereoSource::open(args.inputs, args.read);
  EventPackets packets(source, args.spec.config.packet_events);
  StreamedOutput output(base, params);  // a deadlock leaves none behind
  ProgressLine progress("events");
  DesignOutputs outputs;
  outputs.keep_device_events = false;
  outputs.disparities = [&](std::span<const DisparityEvent> events) {
    output.write(events);
    progress.update(packets.input_events());
  };
  const auto report_document = [&] {
    nlohmann::json document = seed_design_report(
        "run", fmt::format("threefold run: {} on {}", args.spec.design, args.target),
        {args.spec.design}, args.spec.config.defines());
    add_summary(document, "design", args.spec.design);
    add_summary(document, "target", args.target);
    add_summary(document, "recording", joined_paths(args.inputs));
    return document;
  };
  RunOutcome outcome;
  try {
    outcome = run_design_streamed(args.spec, packets, window, outputs);
  } catch (const model::DeadlockError& e) {
    progress.clear();
    if (!args.report.path.empty()) {
      nlohmann::json document = report_document();
      document["deadlock"] = model::deadlock_json(e);
      document["verdict"] = {{"text", "deadlock"}, {"ok", false}};
      write_report(args.report, document);
    }
    throw;
  }
  progress.clear();
  const DesignRun& r = outcome.run;
  if (output.finish() && args.spec.design == "simple")
    fmt::print(stderr,
               "  the simple design aggregates a packet of each camera in turn (--packet-events "
               "{}), so a packet's left events meet the right frame as it stood before that "
               "packet; on a sparse recording that frame is stale and most windows are empty. A "
               "smaller --packet-events, or a canonical-order design, avoids it\n",
               args.spec.config.packet_events);
  for (const EventReader* reader : source.readers()) report_reading(reader->summary());
  print_design_line(args, args.target);
  fmt::print("  ran as             {}\n", outcome.execution_mode);
  fmt::print("  input events       {} (left {}, right {})\n", with_commas(r.counts.input_events),
             with_commas(r.counts.input_per_camera[0]), with_commas(r.counts.input_per_camera[1]));
  fmt::print("  {:<18} {}\n", r.device_stage == "levels" ? "level events" : "aggregated events",
             with_commas(r.counts.aggregated_events));
  fmt::print("  disparity events   {}\n", with_commas(r.counts.disparity_events));
  fmt::print("  kernel invocations {}\n", with_commas(r.kernel_invocations));
  print_device_accounting(r);
  for (const auto& [channel, fill] : outcome.channel_max_fill)
    fmt::print("  channel {:<10} max fill {}\n", channel, fill);
  fmt::print("  wall time          {:.3f} ms\n", r.wall_s * 1e3);
  // How fast this program ran, per second of wall time; the modelled rates (display rate, input
  // rate) are the timing report's, per modelled second.
  std::string cycles_per_s;
  if (outcome.timing)
    cycles_per_s = fmt::format(", {:.2f} Mcycles/s (kernel clock cycles per wall second)",
                               double(outcome.timing->total_cycles) / r.wall_s / 1e6);
  fmt::print("  simulator speed    {} (input events per wall second){}\n",
             format_rate(double(r.counts.input_events) / r.wall_s), cycles_per_s);
  fmt::print("  peak memory        {:.1f} MiB (maximum resident set of this process)\n",
             peak_resident_mib());
  if (outcome.timing) {
    const model::TimingReport& timing = *outcome.timing;
    fmt::print("{}", model::format_timing_report(timing));
    if (args.spec.design == streaming_design_name) print_streaming_limits(args, timing);
    if (!args.timeline_csv.empty()) {
      model::write_timeline_csv(args.timeline_csv, timing);
      fmt::print("wrote {} (throughput timeline, {} us bins)\n", args.timeline_csv.string(),
                 timing.timeline_bin_us);
    }
    if (!args.timing_json.empty()) {
      write_json_file(args.timing_json, model::timing_report_json(timing));
      fmt::print("wrote {}\n", args.timing_json.string());
    }
    if (!args.spec.model.waves.empty())
      fmt::print("wrote {} and {} (open with: gtkwave -a {} {})\n", args.spec.model.waves.string(),
                 gtkw_path(args.spec.model.waves).string(),
                 gtkw_path(args.spec.model.waves).string(), args.spec.model.waves.string());
  }
  if (!args.report.path.empty()) {
    nlohmann::json document = report_document();
    add_summary(document, "events",
                fmt::format("{} in, {} {}, {} disparity", with_commas(r.counts.input_events),
                            with_commas(r.counts.aggregated_events), r.device_stage,
                            with_commas(r.counts.disparity_events)));
    if (outcome.timing) {
      const model::TimingReport& timing = *outcome.timing;
      add_summary(document, "board", timing.board);
      add_summary(document, "modelled display rate",
                  format_rate(timing.display_rate()) + " disparity events");
      document["timings"] = {{{"label", args.spec.design + " on the cycle model"},
                              {"timing", model::timing_report_json(timing)}}};
    }
    document["verdict"] = {{"text", "ran to the end"}, {"ok", true}};
    write_report(args.report, document);
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a design over a stereo recording and write its disparity events (OUT.bin, OUT.csv).\n"
      "Designs: software (the CPU reference), the seed's kernel designs simple, hostpipes,\n"
      "combined, channels, and threefold's own streaming (the whole pipeline on the device, in\n"
      "the SDK's own syntax), built from kernels/stereo/<design>.cl as golden C++, by PoCL, or\n"
      "as the cycle model (--target model: the same events plus a timing report; a deadlock\n"
      "exits 4).\n"
      "Input: LEFT RIGHT, or one file with a camera column.\n"
      "Examples:\n"
      "  threefold run --design software scene/left.dat scene/right.dat -o out/software\n"
      "  threefold run --design channels --target pocl scene/left.dat scene/right.dat\n"
      "  threefold run --design channels --target model --waves waves/channels.vcd \\\n"
      "      --timeline channels_timeline.csv scene/left.dat scene/right.dat\n"
      "  threefold run --design simple --unroll 40 --left-camera 1 --sensor 128x128 nstlogo.txt\n"
      "Your own kernels: a testbench file (YAML, see testbench/README_testbench_files.md) names\n"
      "the kernel file, its buffers and launches:\n"
      "  threefold run --testbench tests/testbenches/compute_units.yaml --target model");
  cmd->add_option("inputs", args->inputs, "LEFT RIGHT, or one stereo file")
      ->expected(0, 2)
      ->check(CLI::ExistingFile);
  args->spec.design = "software";
  cmd->add_option("--design", args->spec.design, "Design to run")
      ->check(CLI::IsMember(all_design_names({"software"})))
      ->default_str("software");
  cmd->add_option("--target", args->target, "Build to run the design's kernels on")
      ->check(CLI::IsMember({"golden", "pocl", "model", "ir"}))
      ->default_str("golden");
  add_testbench_options(*cmd, args->testbench,
                        "A testbench file: run its kernels (golden, pocl, ir or model) instead of "
                        "a design");
  cmd->add_option("--testbench-json", args->testbench.json,
                  "Testbench: write the per-build results as JSON");
  cmd->add_option("-o,--output", args->output, "Write disparity events to OUT.bin and OUT.csv");
  add_stereo_options(*cmd, args->spec.config.params);
  add_kernel_options(*cmd, args->spec);
  add_model_options(*cmd, args->spec.model);
  cmd->add_option("--timeline", args->timeline_csv,
                  "Cycle model: write the throughput timeline (CSV: start_us, input_events, "
                  "disparity_events, display_rate_ev_per_s)");
  cmd->add_option("--timing-json", args->timing_json,
                  "Cycle model: write the timing report as JSON");
  add_report_option(*cmd, args->report);
  add_read_options(*cmd, args->read);
  cmd->callback([args] { run(*args); });
}

}  // namespace threefold::cli
