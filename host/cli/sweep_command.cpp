// threefold sweep: a design's parameter points (a sweep file) estimated and run on the cycle
// model, in parallel processes on this machine or as a Slurm job array; results as CSV and JSON,
// the Pareto front of resources against the modelled input rate, resumable.
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/progress_line.hpp"
#include "cli/report_option.hpp"
#include "designs/design_config.hpp"
#include "file/testbench_file.hpp"
#include "stereo/stereo_recording.hpp"
#include "support/run_process.hpp"
#include "sweep/slurm_array.hpp"
#include "sweep/sweep_file.hpp"
#include "sweep/sweep_point.hpp"
#include "sweep/sweep_results.hpp"

namespace threefold::cli {
namespace {

struct SweepArgs {
  std::filesystem::path spec;
  std::filesystem::path out = "sweep";
  unsigned jobs = 0;  // 0: the core count
  bool slurm = false;
  sweep::SlurmOptions slurm_options;
  bool again = false;
  ReportOptions report;
};

struct PointArgs {
  std::filesystem::path spec;
  std::filesystem::path out;
  int index = -1;
  std::filesystem::path pending;
};

sweep::SweepSpec read_spec(const std::filesystem::path& path) {
  try {
    return sweep::read_sweep_file(path);
  } catch (const testbench::TestbenchError& e) {
    fmt::print(stderr, "threefold: {}\n", e.what());
    throw ExitStatus{1};
  }
}

std::filesystem::path this_program() { return std::filesystem::read_symlink("/proc/self/exe"); }

// One point in a process of its own: a crash or a run that never ends costs that point only.
void run_points_locally(const SweepArgs& args, const sweep::SweepSpec& spec,
                        const std::vector<size_t>& pending) {
  const unsigned jobs =
      args.jobs > 0 ? args.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  size_t finished = 0;
  ProgressLine progress("points", pending.size());
  const std::filesystem::path program = this_program();
  const auto worker = [&] {
    for (size_t at = next++; at < pending.size(); at = next++) {
      const size_t index = pending[at];
      std::string failure;
      try {
        const ProcessResult run =
            run_process({program.string(), "sweep-point", args.spec.string(), "--out",
                         args.out.string(), "--index", std::to_string(index)});
        if (!run.ok()) failure = fmt::format("sweep-point {}: {}", run.status_text(), run.output);
      } catch (const std::exception& e) {
        failure = e.what();  // the program could not be started: this point fails, not the sweep
      }
      if (!failure.empty() && !sweep::stored_result(args.out, spec, spec.points[index]))
        // What went wrong is the point's error, so the sweep records it and goes on.
        sweep::store_result(args.out, {{"parameters", spec.points[index]},
                                       {"key", sweep::point_key(spec, spec.points[index])},
                                       {"error", failure}});
      const std::lock_guard lock(progress_mutex);
      progress.update(++finished, sweep::point_text(spec.points[index]));
    }
  };
  std::vector<std::thread> workers;
  for (unsigned i = 0; i < std::min<size_t>(jobs, pending.size()); ++i)
    workers.emplace_back(worker);
  for (std::thread& t : workers) t.join();
  progress.clear();
  fmt::print("ran {} point{} in {} process{} at a time\n", pending.size(),
             pending.size() == 1 ? "" : "s", std::min<size_t>(jobs, pending.size()),
             jobs == 1 ? "" : "es");
}

std::string rate_text(const nlohmann::json& r) {
  return r.contains("input_rate_mev_per_s")
             ? fmt::format("{:.2f}", r.at("input_rate_mev_per_s").get<double>())
             : "-";
}

// Prints the front and the point chosen from it (its fastest), which it returns.
std::optional<size_t> print_front(const sweep::SweepSpec& spec,
                                  const std::vector<nlohmann::json>& results,
                                  const std::vector<size_t>& front) {
  fmt::print(
      "\nPareto front (device share = the larger of ALMs and M20K, board included; "
      "input rate on the cycle model at the estimated fmax):\n");
  fmt::print("  {:>5} {:>7} {:>7} {:>6} {:>9} {:>9}  {}\n", "point", "ALMs", "M20K", "fmax",
             "Mev/s", "p99 us", "parameters");
  for (const size_t i : front) {
    const nlohmann::json& r = results[i];
    const nlohmann::json& res = r.at("resources");
    fmt::print("  {:>5} {:>6.1f}% {:>6.1f}% {:>6.0f} {:>9} {:>9.2f}  {}\n", i,
               100 * res.at("alm_share").get<double>(), 100 * res.at("m20k_share").get<double>(),
               r.at("fmax_mhz").get<double>(), rate_text(r),
               r.contains("latency_us") ? r.at("latency_us").at("p99").get<double>() : 0.0,
               sweep::point_text(spec.points[i]));
  }
  if (front.empty()) {
    fmt::print("  (no point ran, fits the device and matches the reference)\n");
    return std::nullopt;
  }
  // The front is ordered by device share, so its last point is its fastest.
  const size_t chosen = front.back();
  fmt::print("chosen point {}: {} (the fastest on the front: {} Mev/s modelled input)\n", chosen,
             sweep::point_text(spec.points[chosen]), rate_text(results[chosen]));
  return chosen;
}

// The report: the design's estimate and source at the chosen point (or at its defaults), the
// Pareto plot and every point.
void write_sweep_report(const SweepArgs& args, const sweep::SweepSpec& spec,
                        const std::vector<nlohmann::json>& results,
                        const std::vector<size_t>& front, std::optional<size_t> chosen,
                        size_t failed) {
  KernelConfig config;
  const sweep::SweepPoint& shown = spec.points[chosen.value_or(0)];
  const sweep::SweepStream& stream = sweep::point_stream(spec, shown);
  const SensorSize size = stereo_sensor_size(stream.files, stream.read);
  config.params.width = size.width;
  config.params.height = size.height;
  for (const auto& [name, value] : shown)
    if (name != "stream" && name.find('.') == std::string::npos) config.extra_defines[name] = value;
  nlohmann::json document = seed_design_report(
      "sweep", "threefold sweep: " + spec.design + " (" + args.spec.filename().string() + ")",
      {spec.design}, config.defines());
  add_summary(document, "sweep file", args.spec.string());
  add_summary(document, "design", spec.design);
  add_summary(document, "points",
              fmt::format("{} ({} failed), {} on the Pareto front", spec.points.size(), failed,
                          front.size()));
  if (chosen)
    add_summary(document, "chosen point",
                fmt::format("{}: {} ({} Mev/s modelled input; its estimate is shown)", *chosen,
                            sweep::point_text(spec.points[*chosen]), rate_text(results[*chosen])));
  document["sweep"] = {{"points", results}, {"pareto", front}};
  document["verdict"] = {
      {"text", failed == 0 ? std::string("every point ran")
                           : fmt::format("{} of {} points failed", failed, spec.points.size())},
      {"ok", failed == 0}};
  write_report(args.report, document);
}

void run_sweep(const SweepArgs& args) {
  const sweep::SweepSpec spec = read_spec(args.spec);
  std::filesystem::create_directories(args.out);
  std::vector<size_t> pending;
  for (size_t i = 0; i < spec.points.size(); ++i)
    if (args.again || !sweep::stored_result(args.out, spec, spec.points[i])) pending.push_back(i);
  fmt::print("sweep {}: design {}, {} point{}, {} already done in {}\n", args.spec.string(),
             spec.design, spec.points.size(), spec.points.size() == 1 ? "" : "s",
             spec.points.size() - pending.size(), args.out.string());
  const auto start = std::chrono::steady_clock::now();
  if (!pending.empty()) {
    if (args.slurm) {
      const std::string job =
          sweep::run_slurm_array(this_program(), args.spec, args.out, pending, args.slurm_options);
      fmt::print("Slurm job array {} ({} tasks) finished\n", job, pending.size());
    } else {
      run_points_locally(args, spec, pending);
    }
  }
  const double minutes =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60;
  std::vector<nlohmann::json> results;
  size_t failed = 0;
  for (size_t i = 0; i < spec.points.size(); ++i) {
    auto stored = sweep::stored_result(args.out, spec, spec.points[i]);
    if (!stored)
      stored = nlohmann::json{{"parameters", spec.points[i]},
                              {"key", sweep::point_key(spec, spec.points[i])},
                              {"error", "no result was written for this point"}};
    if (stored->contains("error")) {
      ++failed;
      fmt::print("point {} ({}) failed: {}\n", i, sweep::point_text(spec.points[i]),
                 stored->at("error").get<std::string>());
    }
    results.push_back(std::move(*stored));
  }
  const std::vector<size_t> front = sweep::pareto_front(results);
  sweep::write_results(args.out, spec, results, front);
  if (!pending.empty() && minutes > 0)
    fmt::print("{:.1f} points per minute\n", double(pending.size()) / minutes);
  const std::optional<size_t> chosen = print_front(spec, results, front);
  if (!args.report.path.empty()) write_sweep_report(args, spec, results, front, chosen, failed);
  fmt::print("wrote {} and {}\n", (args.out / "results.csv").string(),
             (args.out / "results.json").string());
  // A point that fails (a ring too small for the stream, a deadlock) is a result of the sweep,
  // listed and kept in the CSV; the sweep fails only when no point ran at all.
  if (failed > 0)
    fmt::print("{} of {} points failed (their error is in results.csv)\n", failed,
               spec.points.size());
  if (failed == spec.points.size()) throw ExitStatus{2};
}

void run_point(const PointArgs& args) {
  const sweep::SweepSpec spec = read_spec(args.spec);
  int index = args.index;
  if (!args.pending.empty()) {
    // A Slurm array task: its line of the pending list.
    const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
    if (!task) throw CLI::ValidationError("--pending", "SLURM_ARRAY_TASK_ID is not set");
    std::ifstream list(args.pending);
    const int line = std::atoi(task);
    for (int n = 0; n <= line && list >> index; ++n) {
    }
    if (!list)
      throw CLI::ValidationError("--pending",
                                 fmt::format("no line {} in {}", line, args.pending.string()));
  }
  if (index < 0 || size_t(index) >= spec.points.size())
    throw CLI::ValidationError("--index",
                               fmt::format("the sweep has points 0 to {}", spec.points.size() - 1));
  // A point that failed (a ring too small, a deadlock) is a result like any other: stored, and
  // the process ends well, so a Slurm array with such points still finishes (sbatch --wait
  // would fail on a task's non-zero status). Only a point that could not be stored fails.
  sweep::store_result(args.out, sweep::run_sweep_point(spec, spec.points[size_t(index)]));
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* command = app.add_subcommand(
      "sweep",
      "Run a design's parameter points (a sweep file) on the estimator and the cycle model:\n"
      "resources, fmax, modelled input rate, latency and stalls per point, the Pareto front of\n"
      "device share against input rate, results.csv and results.json. Points already done are\n"
      "not run again. A sweep file (YAML):\n"
      "  design: streaming\n"
      "  streams:\n"
      "    scene: {left: build/scene/left.dat, right: build/scene/right.dat}\n"
      "    persons: {file: moving_persons.stereo.txt, sensor: 128x128, one_based: true}\n"
      "  board: {host_pipe_ns_per_word: 10}      # board-profile figures for every point\n"
      "  grid:                                   # every combination\n"
      "    SAD_PARALLEL: [8, 16, 32]             # a kernel define (-D)\n"
      "    depth.expired: [4, 64]                # a channel depth of the model\n"
      "    board.pcie_latency_us: [20]           # a board figure\n"
      "    stream: [scene]                       # default: every stream\n"
      "  points:                                 # listed points, besides the grid\n"
      "    - {SAD_PARALLEL: 4}\n"
      "Examples:\n"
      "  threefold sweep tests/sweeps/streaming_small.yaml -o build/sweep -j 2\n"
      "  threefold sweep my_sweep.yaml -o sweep --slurm --partition=short --time=00:20:00");
  command->add_option("spec", args->spec, "The sweep file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("-o,--out", args->out, "Results folder (points/, results.csv, results.json)")
      ->capture_default_str();
  command->add_option("-j,--jobs", args->jobs,
                      "Points run at the same time (default: the core count)");
  command->add_flag("--again", args->again, "Run every point again, even those already done");
  command->add_flag("--slurm", args->slurm,
                    "Submit the points as a Slurm job array (sbatch --array, one point per task) "
                    "and gather the results when it has finished");
  command->add_option("--partition", args->slurm_options.partition,
                      "With --slurm: sbatch --partition");
  command->add_option("--time", args->slurm_options.time_limit,
                      "With --slurm: sbatch --time (a task's time limit)");
  command->add_option(
      "--sbatch-arg", args->slurm_options.sbatch_args,
      "With --slurm: another sbatch option, e.g. --sbatch-arg=--mem=4G (repeatable)");
  add_report_option(*command, args->report);
  command->callback([args] { run_sweep(*args); });

  auto point = std::make_shared<PointArgs>();
  CLI::App* one = app.add_subcommand(
      "sweep-point", "Run one point of a sweep file and store its result (what sweep runs)");
  one->group("");  // internal: not listed in the help
  one->add_option("spec", point->spec, "The sweep file")->required()->check(CLI::ExistingFile);
  one->add_option("--out", point->out, "Results folder")->required();
  one->add_option("--index", point->index, "The point's index in the sweep file's order");
  one->add_option(
      "--pending", point->pending,
      "A Slurm array task: the list of pending points, SLURM_ARRAY_TASK_ID picks the line");
  one->callback([point] { run_point(*point); });
}

}  // namespace threefold::cli
