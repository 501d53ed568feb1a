// threefold eval: match rate, MAE, 1PE, 2PE, density and the disparity histogram.
#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/zero_disparity_hint.hpp"
#include "stereo/disparity_io.hpp"
#include "stereo/evaluation.hpp"

namespace threefold::cli {
namespace {

struct EvalArgs {
  std::filesystem::path output, truth;
  ReadOptions read;
  bool json = false;
  size_t peaks = 3;
};

void print_histogram(const EvaluationResult& r) {
  const uint64_t peak =
      r.histogram.empty() ? 0 : *std::max_element(r.histogram.begin(), r.histogram.end());
  fmt::print("  disparity histogram (output events per d):\n");
  for (size_t d = 0; d < r.histogram.size(); ++d) {
    const uint64_t n = r.histogram[d];
    const size_t bar = peak ? size_t((n * 50 + peak - 1) / peak) : 0;
    const uint64_t truth = d < r.truth_histogram.size() ? r.truth_histogram[d] : 0;
    fmt::print("    {:>3} {:>9}  {:<50}{}\n", d, with_commas(n), std::string(bar, '#'),
               r.evaluated ? fmt::format("  truth {}", with_commas(truth)) : "");
  }
}

void run_eval(const EvalArgs& args) {
  const auto events = read_disparity_events(args.output);
  const EvaluationResult r =
      args.truth.empty() ? evaluate(events) : evaluate(events, args.truth, args.read);
  if (!args.truth.empty()) report_reading(r.truth_read);
  warn_if_zero_disparity_dominates(r.histogram);
  const auto peaks = r.largest_peaks(args.peaks);
  if (args.json) {
    nlohmann::json j{{"disparity_events", r.disparity_events},
                     {"histogram", r.histogram},
                     {"largest_peaks", peaks}};
    if (!args.truth.empty()) {
      j.update({{"evaluated", r.evaluated},
                {"without_truth", r.without_truth},
                {"left_input_events", r.left_input_events},
                {"match_rate", r.match_rate()},
                {"mean_abs_error_px", r.mean_abs_error()},
                {"one_pe", r.one_pe()},
                {"two_pe", r.two_pe()},
                {"density", r.density()},
                {"truth_histogram", r.truth_histogram}});
    }
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("{}\n", args.output.string());
  fmt::print("  disparity events   {}\n", with_commas(r.disparity_events));
  if (!args.truth.empty()) {
    fmt::print("  with ground truth  {} ({} without: noise or no left event at (t, x, y))\n",
               with_commas(r.evaluated), with_commas(r.without_truth));
    // Most events without truth is not noise: the two files do not describe the same pixels
    // (unless they cover different times: said below).
    if (r.without_truth - r.without_truth_outside_truth_span > r.evaluated)
      fmt::print(stderr,
                 "warning: {} of {} disparity events have no ground truth at their (t, x, y): "
                 "the files likely disagree on coordinates, not noise. Is the truth file "
                 "1-based (--one-based)? Is the left camera the one the run used "
                 "(--left-camera)? Is the sensor size the same?\n",
                 with_commas(r.without_truth), with_commas(r.disparity_events));
    fmt::print("  match rate         {:.2f}% (|d - d_gt| <= 1)\n", 100 * r.match_rate());
    fmt::print("  mean abs error     {:.3f} px\n", r.mean_abs_error());
    fmt::print("  1PE                {:.2f}% (error > 1 px)\n", 100 * r.one_pe());
    fmt::print("  2PE                {:.2f}% (error > 2 px)\n", 100 * r.two_pe());
    fmt::print(
        "  density            {:.4f} disparity events per left input event ({} left events)\n",
        r.density(), with_commas(r.left_input_events));
    // An output of part of the recording against the whole truth, or the other way round.
    if (r.disparity_events > 0 && (r.truth_span_covered() < 0.95 || r.output_span_covered() < 0.95))
      fmt::print(stderr,
                 "warning: the disparity events cover t = {} .. {} us, the ground truth's left "
                 "events t = {} .. {} us: {:.1f}% of the truth's span and {:.1f}% of the "
                 "output's are common to both ({} disparity events without truth lie outside "
                 "the truth's span). Over the common span the density is {:.4f}. Were both made "
                 "from the same recording, whole?\n",
                 r.output_span_us[0], r.output_span_us[1], r.truth_span_us[0], r.truth_span_us[1],
                 100 * r.truth_span_covered(), 100 * r.output_span_covered(),
                 with_commas(r.without_truth_outside_truth_span), r.density_in_common_span());
  }
  fmt::print("  largest peaks      {}\n", fmt::join(peaks, ", "));
  print_histogram(r);
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Evaluate disparity events (OUT.bin or OUT.csv from `threefold run`) against per-event\n"
      "ground truth: a stereo text file `t x y p camera d_gt` such as the truth.txt of\n"
      "`threefold sim`. Without ground truth, prints the disparity histogram only.\n"
      "Match rate: share with |d - d_gt| <= 1; 1PE / 2PE: share with error over 1 / 2 px;\n"
      "density: disparity events per left input event.\n"
      "Examples:\n"
      "  threefold eval out/software.bin scene/truth.txt\n"
      "  threefold eval --peaks 5 out/nst.bin");
  cmd->add_option("output", args->output, "Disparity events")->required()->check(CLI::ExistingFile);
  cmd->add_option("ground_truth", args->truth, "Ground truth (stereo text with a sixth column)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--peaks", args->peaks, "How many of the largest histogram peaks to list")
      ->default_val(3);
  cmd->add_flag("--json", args->json, "Print the result as JSON");
  add_read_options(*cmd, args->read);
  cmd->callback([args] { run_eval(*args); });
}

}  // namespace threefold::cli
