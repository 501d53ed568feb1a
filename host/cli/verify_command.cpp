// threefold verify: every build of a design on the same streams; bit-identical or not, and where.
#include <fmt/format.h>

#include <filesystem>

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <tuple>
#include <utility>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/design_defines.hpp"
#include "cli/progress_line.hpp"
#include "cli/report_option.hpp"
#include "cli/stereo_options.hpp"
#include "cli/testbench_commands.hpp"
#include "runner/verdict.hpp"
#include "stereo/evaluation.hpp"

namespace threefold::cli {
namespace {

struct VerifyArgs {
  std::vector<std::filesystem::path> inputs;
  std::string design = "all";
  std::vector<std::string> targets{"golden", "pocl"};
  std::filesystem::path truth;
  std::filesystem::path json;
  ReportOptions report;
  RunSpec spec;
  ReadOptions read;
  TestbenchCommand testbench;
  bool targets_given = false;
  bool expect_paper_order = false;
};

std::string show(const PixelEvent& e) {
  return fmt::format("(t {} x {} y {} value {} {})", e.t_us, e.x, e.y, e.value,
                     camera_name(e.camera));
}
std::string show(const DisparityEvent& e) {
  return fmt::format("(t {} x {} y {} d {} sad {})", e.t_us, e.x, e.y, e.disparity, e.sad);
}

// "" when identical, else where the first difference is.
template <typename T>
std::string first_difference(const std::vector<T>& a, const std::vector<T>& b,
                             std::string_view what, std::string_view name_a,
                             std::string_view name_b) {
  const size_t n = std::min(a.size(), b.size());
  for (size_t i = 0; i < n; ++i)
    if (!(a[i] == b[i]))
      return fmt::format("{} #{}: {} {} vs {} {}", what, i, name_a, show(a[i]), name_b, show(b[i]));
  if (a.size() != b.size())
    return fmt::format("{}: {} has {}, {} has {} (the first {} agree)", what, name_a, a.size(),
                       name_b, b.size(), n);
  return "";
}

// The same events regardless of order: what a design whose host reorders the cameras' events
// must still produce (aggregation is per camera, so only the interleaving may change).
bool same_multiset(std::vector<PixelEvent> a, std::vector<PixelEvent> b) {
  auto key = [](const PixelEvent& e) {
    return std::tuple(e.t_us, int(e.camera), e.y, e.x, e.value);
  };
  auto less = [&](const PixelEvent& l, const PixelEvent& r) { return key(l) < key(r); };
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  return a == b;
}

struct Row {
  std::string design, target, mode;
  DesignRun run;
  std::string difference;  // against the design's first target
  std::optional<model::TimingReport> timing;
};

// The model's rates beside the paper's Table 1, with the ratios to `simple`, and the software
// reference's measured rate on this machine (`reference`, one core, this run): display rates
// (disparity events per second, the paper's figure) and input rates (input events per second).
// Whether the model's rates rank the designs as the paper's Table 1 does; nullopt when the model
// did not run simple, combined and channels.
std::optional<bool> print_paper_comparison(const std::vector<Row>& rows,
                                           const DesignRun& reference) {
  std::map<std::string, const model::TimingReport*> modelled;
  for (const Row& row : rows)
    if (row.timing) modelled[row.design] = &*row.timing;
  if (modelled.empty()) return std::nullopt;
  const nlohmann::json table = paper_table1_json();
  const nlohmann::json& paper = table.at("designs");
  const auto display = [&](const std::string& d) { return modelled.at(d)->display_rate(); };
  const auto input = [&](const std::string& d) {
    const model::TimingReport& t = *modelled.at(d);
    return t.total_cycles ? double(t.input_events) / t.modelled_s() : 0.0;
  };
  fmt::print(
      "modelled rates beside the paper's Table 1 (the model at each design's estimated fmax):\n");
  fmt::print("  {:<10} {:>14} {:>9} {:>14} {:>9} {:>14}\n", "design", "display", "/ simple",
             "paper display", "/ simple", "input");
  const double model_simple = modelled.count("simple") ? display("simple") : 0;
  const double paper_simple = paper.at("simple").at("display_rate_ev_per_s").get<double>();
  for (const std::string& design : all_design_names()) {
    if (!modelled.count(design)) continue;
    const bool in_paper = paper.contains(design);
    const double p = in_paper ? paper.at(design).at("display_rate_ev_per_s").get<double>() : 0;
    fmt::print("  {:<10} {:>14} {:>9} {:>14} {:>9} {:>14}\n", design, format_rate(display(design)),
               model_simple > 0 ? fmt::format("{:.2f}x", display(design) / model_simple) : "-",
               in_paper ? format_rate(p) : "not run",
               in_paper ? fmt::format("{:.2f}x", p / paper_simple) : "-",
               format_rate(input(design)));
  }
  const double reference_rate =
      reference.wall_s > 0 ? double(reference.counts.input_events) / reference.wall_s : 0;
  fmt::print("  {:<10} {:>14} {:>9} {:>14} {:>9} {:>14}  (measured: one core of this machine)\n",
             "software",
             format_rate(reference_rate * double(reference.counts.disparity_events) /
                         double(std::max<uint64_t>(1, reference.counts.input_events))),
             "-", format_rate(table.at("software").at("display_rate_ev_per_s").get<double>()), "-",
             format_rate(reference_rate));
  if (modelled.count("streaming") && reference.counts.disparity_events > 0) {
    // The paper counts disparity events; this stream's input per disparity event converts.
    const double input_per_disparity =
        double(reference.counts.input_events) / double(reference.counts.disparity_events);
    const double paper_best = paper.at("channels").at("display_rate_ev_per_s").get<double>();
    fmt::print(
        "  streaming: {} input events per modelled second = {:.1f}x the paper's best design "
        "(channels, {} display = about {} input on this stream, {:.2f} input events per "
        "disparity event), {:.1f}x the software reference here\n",
        format_rate(input("streaming")), input("streaming") / (paper_best * input_per_disparity),
        format_rate(paper_best), format_rate(paper_best * input_per_disparity), input_per_disparity,
        reference_rate > 0 ? input("streaming") / reference_rate : 0.0);
  }
  if (modelled.count("simple") && modelled.count("combined") && modelled.count("channels")) {
    const bool order =
        display("simple") < display("combined") && display("combined") < display("channels");
    fmt::print("  order simple < combined < channels (the paper's): {}\n",
               order ? "holds in the model" : "DOES NOT hold in the model");
    return order;
  }
  return std::nullopt;
}

void run_verify(VerifyArgs& args) {
  if (!args.testbench.testbench.empty()) {
    if (!args.inputs.empty())
      throw CLI::ValidationError("--testbench", "give a testbench file or LEFT RIGHT, not both");
    args.testbench.targets =
        args.targets_given ? args.targets : std::vector<std::string>{"golden", "ir", "model"};
    args.testbench.json = args.json;
    args.testbench.report = args.report;
    run_testbench_command(args.testbench, true);
    return;
  }
  if (args.inputs.empty())
    throw CLI::ValidationError("inputs", "give LEFT RIGHT (or one stereo file), or --testbench TB");
  warn_unused_design_defines(args.spec.config.extra_defines);
  check_distinct_cameras(args.inputs);
  const auto recording = load_stereo_recording(args.inputs, args.read);
  report_reading(recording.reads);
  check_both_cameras(recording, args.inputs, args.read);
  adopt_sensor_size(recording.sensor_size(), args.spec.config.params);
  std::vector<std::string> designs;
  if (args.design == "all") {
    designs = all_design_names();
  } else {
    designs.push_back(args.design);
  }
  std::vector<Target> targets;
  for (const auto& t : args.targets) {
    const auto target = parse_target(t);
    if (!target)
      throw CLI::ValidationError("--targets",
                                 "unknown target '" + t + "' (golden, pocl, model, ir)");
    targets.push_back(*target);
  }

  RunSpec reference_spec = args.spec;
  reference_spec.design = "software";
  const DesignRun reference = run_design(reference_spec, recording.events).run;
  std::optional<EvaluationResult> reference_quality;
  if (!args.truth.empty())
    reference_quality = evaluate(reference.disparities, args.truth, args.read);

  std::vector<Row> rows;
  bool all_identical = true;
  ProgressLine progress("runs", designs.size() * targets.size());
  nlohmann::json json = nlohmann::json::array();
  for (const auto& design : designs) {
    const size_t first = rows.size();
    for (Target target : targets) {
      RunSpec spec = args.spec;
      spec.design = design;
      spec.target = target;
      progress.update(rows.size(), fmt::format("{} on {}", design, target_name(target)));
      RunOutcome outcome = run_design(spec, recording.events);
      Row row{
          design, std::string(target_name(target)), outcome.execution_mode, std::move(outcome.run),
          "",     std::move(outcome.timing)};
      if (rows.size() > first) {
        const Row& base = rows[first];
        row.difference =
            first_difference(base.run.device_events, row.run.device_events,
                             base.run.device_stage + " event", base.target, row.target);
        if (row.difference.empty())
          row.difference = first_difference(base.run.disparities, row.run.disparities,
                                            "disparity event", base.target, row.target);
        all_identical &= row.difference.empty();
      }
      rows.push_back(std::move(row));
    }
  }
  progress.clear();

  const auto& p = args.spec.config.params;
  fmt::print("threefold verify: {} input events ({}x{}, deadline {} us, B = {}, D = {})\n",
             with_commas(recording.events.size()), p.width, p.height, p.deadline_us, p.block_radius,
             p.disparities);
  fmt::print("{:<10} {:<7} {:>11} {:>12} {:>11} {:>10}  {}\n", "design", "target", "events in",
             "device out", "disparity", "identical", "vs software reference");
  for (const Row& row : rows) {
    const bool is_first = &row == &rows.front() || (&row - 1)->design != row.design;
    const std::string identical = is_first ? "(base)" : row.difference.empty() ? "yes" : "NO";
    std::string versus;
    const bool same_as_reference = row.run.disparities == reference.disparities;
    if (same_as_reference) {
      versus = "identical";
    } else if (!row.run.canonical_order && row.run.device_stage == "aggregated" &&
               !same_multiset(row.run.device_events, reference.device_events)) {
      versus = "DIFFERS: not the reference's aggregated events even as a multiset (BUG)";
      all_identical = false;
    } else if (reference_quality) {
      const auto q = evaluate(row.run.disparities, args.truth, args.read);
      versus = fmt::format(
          "differs{}: match rate {:.2f}% vs {:.2f}% ({:+.2f} points)",
          row.run.canonical_order ? " (BUG: canonical order)" : " (non-canonical order)",
          100 * q.match_rate(), 100 * reference_quality->match_rate(),
          100 * (q.match_rate() - reference_quality->match_rate()));
    } else {
      versus = row.run.canonical_order
                   ? "DIFFERS (BUG: canonical order)"
                   : "same aggregated events, other order (non-canonical host); --truth compares";
    }
    if (!same_as_reference && row.run.canonical_order) all_identical = false;
    fmt::print("{:<10} {:<7} {:>11} {:>12} {:>11} {:>10}  {}\n", row.design, row.target,
               with_commas(row.run.counts.input_events),
               fmt::format("{} {}", with_commas(row.run.counts.aggregated_events),
                           row.run.device_stage == "levels" ? "lvl" : "agg"),
               with_commas(row.run.counts.disparity_events), identical, versus);
    if (!row.difference.empty()) fmt::print("    first difference: {}\n", row.difference);
    json.push_back({{"design", row.design},
                    {"target", row.target},
                    {"mode", row.mode},
                    {"input_events", row.run.counts.input_events},
                    {"device_stage", row.run.device_stage},
                    {"device_events", row.run.counts.aggregated_events},
                    {"disparity_events", row.run.counts.disparity_events},
                    {"identical_to_first_target", row.difference.empty()},
                    {"first_difference", row.difference},
                    {"identical_to_software_reference", same_as_reference},
                    {"timing", row.timing ? model::timing_report_json(*row.timing)
                                          : nlohmann::json(nullptr)}});
  }
  const std::optional<bool> paper_order = print_paper_comparison(rows, reference);
  if (!args.report.path.empty()) {
    nlohmann::json document =
        seed_design_report("verify", fmt::format("threefold verify: {}", fmt::join(designs, ", ")),
                           designs, args.spec.config.defines());
    add_summary(document, "recording", joined_paths(args.inputs));
    add_summary(document, "input events", with_commas(recording.events.size()));
    add_summary(document, "designs", fmt::format("{}", fmt::join(designs, ", ")));
    add_summary(document, "targets", fmt::format("{}", fmt::join(args.targets, ", ")));
    if (paper_order)
      add_summary(document, "simple < combined < channels (the paper's order)",
                  *paper_order ? "holds in the model" : "does NOT hold in the model");
    document["verify"] = json;
    document["timings"] = nlohmann::json::array();
    for (const Row& row : rows)
      if (row.timing)
        document["timings"].push_back({{"label", row.design + " on the cycle model"},
                                       {"timing", model::timing_report_json(*row.timing)}});
    document["verdict"] = {{"text", all_identical ? "all builds bit-identical" : "DIFFERENCES"},
                           {"ok", all_identical}};
    write_report(args.report, document);
  }
  // How each non-golden build ran (golden has one way only).
  bool builds_heading = false;
  for (const Row& row : rows) {
    if (row.target == "golden") continue;
    if (!std::exchange(builds_heading, true)) fmt::print("builds:\n");
    fmt::print("  {:<10} {:<7} {}\n", row.design, row.target, row.mode);
  }
  if (!args.json.empty()) {
    std::ofstream(args.json) << json.dump(2) << "\n";
    fmt::print("wrote {}\n", args.json.string());
  }
  fmt::print("{}\n", all_identical ? "verdict: all builds bit-identical"
                                   : "verdict: DIFFERENCES (see above)");
  if (!all_identical) throw ExitStatus{int(testbench::VerifyStatus::different)};
  if (args.expect_paper_order && paper_order != true) {
    fmt::print(stderr, "threefold verify: {}\n",
               paper_order ? "the model's display rates do not rank simple < combined < channels"
                           : "--expect-paper-order needs the model among the targets and the "
                             "designs simple, combined and channels");
    throw ExitStatus{int(testbench::VerifyStatus::paper_order_differs)};
  }
}

}  // namespace

void add_verify_command(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Run a design (or all) on several builds over the same stereo recording and compare the\n"
      "device's events and the disparity events bit for bit; also compare with the software\n"
      "reference. Exit status 3 on any difference between builds (or a canonical-order design\n"
      "that differs from the reference); 6 with --expect-paper-order when the model does not\n"
      "rank the designs as the paper does.\n"
      "Examples:\n"
      "With the model among the targets, its modelled display rates are printed beside the\n"
      "paper's Table 1.\n"
      "  threefold verify --design all --targets golden,pocl,model scene/left.dat scene/right.dat\n"
      "  threefold verify --design channels --truth scene/truth.txt scene/left.dat "
      "scene/right.dat");
  cmd->add_option("inputs", args->inputs, "LEFT RIGHT, or one stereo file")
      ->expected(0, 2)
      ->check(CLI::ExistingFile);
  cmd->add_option("--design", args->design, "A design, or all")
      ->check(CLI::IsMember(all_design_names({"all"})))
      ->default_str("all");
  // One comma-separated token, so that LEFT RIGHT after it stay positional.
  cmd->add_option_function<std::string>(
         "--targets",
         [args](const std::string& list) {
           args->targets_given = true;
           args->targets.clear();
           for (size_t start = 0; start <= list.size();) {
             const size_t comma = std::min(list.find(',', start), list.size());
             if (comma > start) args->targets.push_back(list.substr(start, comma - start));
             start = comma + 1;
           }
         },
         "Builds to compare, comma-separated, the first is the base: golden, pocl, ir")
      ->type_name("LIST")
      ->default_str("golden,pocl");
  cmd->add_option("--truth", args->truth,
                  "Ground truth (t x y p camera d): compares match rates where a design differs "
                  "from the reference")
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", args->json, "Also write the table as JSON");
  add_report_option(*cmd, args->report);
  cmd->add_flag("--expect-paper-order", args->expect_paper_order,
                "Exit 6 unless the model's display rates rank simple < combined < channels, as "
                "the paper's Table 1 does (needs the model and those designs)");
  add_testbench_options(*cmd, args->testbench,
                        "A testbench file: run its kernels on every target (default "
                        "golden,ir,model) and compare its buffers bit for bit (exit 3 on a "
                        "difference, 4 on a deadlock, 5 on a timeout)");
  add_stereo_options(*cmd, args->spec.config.params);
  add_kernel_options(*cmd, args->spec);
  add_model_options(*cmd, args->spec.model);
  add_read_options(*cmd, args->read);
  cmd->callback([args] { run_verify(*args); });
}

}  // namespace threefold::cli
