// threefold depths: per channel of a design, the smallest depth that runs a recording without
// deadlock in the cycle model, and the smallest that reaches 99% of the unbounded throughput.
#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/design_defines.hpp"
#include "cli/progress_line.hpp"
#include "cli/report_option.hpp"
#include "cli/stereo_options.hpp"
#include "cycle/depth_search.hpp"
#include "file/testbench_file.hpp"
#include "frontend/sdk_frontend.hpp"
#include "runner/testbench_depths.hpp"

namespace threefold::cli {
namespace {

struct DepthsArgs {
  std::vector<std::filesystem::path> inputs;
  RunSpec spec;
  ReadOptions read;
  int max_depth = 1024;
  double fraction = 0.99;
  size_t limit_events = 0;
  std::filesystem::path json;
  std::filesystem::path testbench;
  ReportOptions report;
};

// The table of found depths (and its JSON), for a design or a testbench; returns the JSON.
nlohmann::json print_depths(const std::vector<model::ChannelDepths>& found,
                            const DepthsArgs& args) {
  fmt::print("  {:<12} {:>9} {:>16} {:>20} {:>16} {:>7}\n", "channel", "declared",
             "deadlock-free at", fmt::format("{:.0f}% throughput at", args.fraction * 100),
             fmt::format("cycles at {}", args.max_depth), "trials");
  nlohmann::json json = nlohmann::json::array();
  for (const auto& c : found) {
    auto show = [&](const std::optional<int>& d) {
      return d ? std::to_string(*d) : fmt::format("> {}", args.max_depth);
    };
    fmt::print("  {:<12} {:>9} {:>16} {:>20} {:>16} {:>7}\n", c.channel, c.declared_depth,
               show(c.deadlock_free_depth), show(c.throughput_depth), c.unbounded_cycles, c.trials);
    json.push_back(
        {{"channel", c.channel},
         {"declared_depth", c.declared_depth},
         {"deadlock_free_depth",
          c.deadlock_free_depth ? nlohmann::json(*c.deadlock_free_depth) : nullptr},
         {"throughput_depth", c.throughput_depth ? nlohmann::json(*c.throughput_depth) : nullptr},
         {"throughput_fraction", args.fraction},
         {"unbounded_cycles", c.unbounded_cycles},
         {"max_depth", args.max_depth}});
  }
  if (!args.json.empty()) {
    write_json_file(args.json, json);
    fmt::print("wrote {}\n", args.json.string());
  }
  return json;
}

// One model run of the search, for the report's throughput-against-depth plots: the channel
// whose depth differs from its declared one (every channel, for the run as declared).
void record_trial(const std::map<std::string, int>& declared,
                  const std::map<std::string, int>& trial_depths, std::optional<uint64_t> cycles,
                  nlohmann::json& trials) {
  const auto add = [&](const std::string& channel, int depth) {
    trials.push_back({{"channel", channel},
                      {"depth", depth},
                      {"cycles", cycles ? nlohmann::json(*cycles) : nullptr}});
  };
  bool any = false;
  for (const auto& [name, depth] : trial_depths)
    if (declared.count(name) && declared.at(name) != depth) {
      add(name, depth);
      any = true;
    }
  if (!any)
    for (const auto& [name, depth] : declared) add(name, depth);
}

// The search's length depends on where each channel's answer lies, so no total: what is done,
// at what rate, and the depths being tried.
void show_trial(const std::map<std::string, int>& depths, ProgressLine& progress,
                uint64_t& trials) {
  std::string shown;
  for (const auto& [name, depth] : depths)
    shown += fmt::format("{}{}={}", shown.empty() ? "" : " ", name, depth);
  progress.update(trials++, shown);
}

void run_testbench_depths(DepthsArgs& args) {
  testbench::Testbench tb = testbench::read_testbench(args.testbench);
  const model::SdkModule parsed = model::compile_sdk_source(tb.source());
  testbench::check_against_program(tb, parsed.program);
  ProgressLine progress("model runs");
  uint64_t trials = 0;
  const auto found = testbench::search_testbench_depths(
      tb, parsed.program, args.max_depth, args.fraction,
      [&](const std::map<std::string, int>& depths) { show_trial(depths, progress, trials); });
  progress.clear();
  fmt::print("threefold depths: testbench {}, {} channel{}\n", args.testbench.filename().string(),
             found.declared.size(), found.declared.size() == 1 ? "" : "s");
  if (found.declared_cycles)
    fmt::print("  as declared: {} cycles\n", *found.declared_cycles);
  else
    fmt::print("  as declared: deadlocks\n");
  const nlohmann::json channels = print_depths(found.channels, args);
  if (!args.report.path.empty()) {
    nlohmann::json document = {
        {"kind", "depths"},
        {"title", "threefold depths: " + args.testbench.filename().string()},
        {"summary", nlohmann::json::array()},
        {"depths", {{"channels", channels}, {"trials", nlohmann::json::array()}}}};
    add_summary(document, "testbench", args.testbench.string());
    add_summary(
        document, "as declared",
        found.declared_cycles ? fmt::format("{} cycles", *found.declared_cycles) : "deadlocks");
    add_summary(document, "note", "a testbench's search does not record its trials: no plots");
    write_report(args.report, document);
  }
}

void run_depths(DepthsArgs& args) {
  if (!args.testbench.empty()) {
    if (!args.inputs.empty())
      throw CLI::ValidationError("--testbench", "give a testbench file or LEFT RIGHT, not both");
    run_testbench_depths(args);
    return;
  }
  if (args.inputs.empty())
    throw CLI::ValidationError("inputs", "give LEFT RIGHT (or one stereo file), or --testbench TB");
  warn_unused_design_defines(args.spec.config.extra_defines);
  check_distinct_cameras(args.inputs);
  auto recording = load_stereo_recording(args.inputs, args.read);
  report_reading(recording.reads);
  check_both_cameras(recording, args.inputs, args.read);
  adopt_sensor_size(recording.sensor_size(), args.spec.config.params);
  if (args.limit_events > 0 && recording.events.size() > args.limit_events)
    recording.events.resize(args.limit_events);
  args.spec.target = Target::model;
  args.spec.model.waves.clear();

  // The channels, and their declared depths, from one run as declared.
  const RunOutcome declared = run_design(args.spec, recording.events);
  std::map<std::string, int> depths;
  for (const auto& c : declared.timing->channels) depths[c.name] = c.depth;
  fmt::print("threefold depths: design {}, {} input events, {} channel{}\n", args.spec.design,
             with_commas(recording.events.size()), depths.size(), depths.size() == 1 ? "" : "s");
  if (depths.empty()) {
    fmt::print("  the design has no channels\n");
    if (!args.report.path.empty()) {
      nlohmann::json document =
          seed_design_report("depths", "threefold depths: " + args.spec.design, {args.spec.design},
                             args.spec.config.defines());
      add_summary(document, "design", args.spec.design + " (no channels: nothing to size)");
      write_report(args.report, document);
    }
    return;
  }
  fmt::print("  as declared: {} cycles ({:.3f} ms modelled)\n", declared.timing->total_cycles,
             declared.timing->modelled_s() * 1e3);
  ProgressLine progress("model runs");
  uint64_t trials = 0;
  nlohmann::json trial_json = nlohmann::json::array();
  const model::DepthTrial trial = [&](const std::map<std::string, int>& trial_depths) {
    RunSpec spec = args.spec;
    spec.model.depths = trial_depths;
    show_trial(trial_depths, progress, trials);
    std::optional<uint64_t> cycles;
    try {
      cycles = run_design(spec, recording.events).timing->total_cycles;
    } catch (const model::DeadlockError&) {
    }
    record_trial(depths, trial_depths, cycles, trial_json);
    return cycles;
  };
  const auto found = model::search_depths(trial, depths, args.max_depth, args.fraction);
  progress.clear();
  const nlohmann::json channels = print_depths(found, args);
  if (!args.report.path.empty()) {
    nlohmann::json document = seed_design_report("depths", "threefold depths: " + args.spec.design,
                                                 {args.spec.design}, args.spec.config.defines());
    add_summary(document, "design", args.spec.design);
    add_summary(document, "input events", with_commas(recording.events.size()));
    add_summary(document, "as declared",
                fmt::format("{} cycles ({:.3f} ms modelled)", declared.timing->total_cycles,
                            declared.timing->modelled_s() * 1e3));
    add_summary(document, "model runs", std::to_string(trials));
    document["depths"] = {{"channels", channels}, {"trials", trial_json}};
    document["timings"] = {{{"label", args.spec.design + " as declared"},
                            {"timing", model::timing_report_json(*declared.timing)}}};
    write_report(args.report, document);
  }
}

}  // namespace

void add_depths_command(CLI::App& app) {
  auto args = std::make_shared<DepthsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "depths",
      "Size a design's channels in the cycle model over a recording: per channel (the others at\n"
      "their declared depths), the smallest depth that runs without deadlock and the smallest\n"
      "that reaches 99% of the throughput at --max-depth (taken as unbounded). Binary search:\n"
      "about 2 log2(max-depth) model runs per channel; --limit-events shortens each.\n"
      "Examples:\n"
      "  threefold depths --design channels scene/left.dat scene/right.dat\n"
      "  threefold depths --design hostpipes --limit-events 20000 --max-depth 256 "
      "scene/left.dat scene/right.dat\n"
      "  threefold depths --testbench tests/testbenches/autorun_stage.yaml --max-depth 64");
  cmd->add_option("inputs", args->inputs, "LEFT RIGHT, or one stereo file")
      ->expected(0, 2)
      ->check(CLI::ExistingFile);
  args->spec.design = "channels";
  cmd->add_option("--design", args->spec.design, "Design whose channels to size")
      ->check(CLI::IsMember(design_names()))
      ->default_str("channels");
  cmd->add_option("--max-depth", args->max_depth, "Largest depth tried, taken as unbounded")
      ->default_val(args->max_depth)
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--fraction", args->fraction, "Throughput fraction of the unbounded depth")
      ->default_val(args->fraction)
      ->check(CLI::Range(0.01, 1.0));
  cmd->add_option("--limit-events", args->limit_events, "Use only the first N input events");
  cmd->add_option("--json", args->json, "Also write the depths as JSON");
  add_report_option(*cmd, args->report);
  cmd->add_option("--testbench", args->testbench,
                  "Size the channels of a testbench file's kernels instead of a design's")
      ->check(CLI::ExistingFile);
  add_stereo_options(*cmd, args->spec.config.params);
  add_kernel_options(*cmd, args->spec);
  add_model_options(*cmd, args->spec.model);
  add_read_options(*cmd, args->read);
  cmd->callback([args] { run_depths(*args); });
}

}  // namespace threefold::cli
