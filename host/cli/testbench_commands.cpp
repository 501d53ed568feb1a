#include "cli/testbench_commands.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "cli/commands.hpp"
#include "cli/report_option.hpp"
#include "cycle/cycle_sim.hpp"
#include "estimator/channel_graph.hpp"
#include "estimator/design_estimate.hpp"
#include "file/testbench_file.hpp"
#include "frontend/sdk_frontend.hpp"
#include "frontend/sdk_hls.hpp"
#include "golden/sdk_golden_backend.hpp"
#include "model_cycle/deadlock_json.hpp"
#include "model_cycle/sdk_model_backend.hpp"
#include "model_cycle/timing_report.hpp"
#include "pocl/sdk_pocl_backend.hpp"
#include "report/estimate_json.hpp"
#include "report/html_report.hpp"
#include "runner/testbench_run.hpp"
#include "runner/verdict.hpp"
#include "runtime/thread_runtime.hpp"
#include "support/content_hash.hpp"
#include "support/text_file.hpp"

namespace threefold::cli {
namespace {

using testbench::Testbench;
using testbench::TestbenchRun;

using testbench::VerifyStatus;

[[noreturn]] void exit_with(VerifyStatus status) { throw ExitStatus{int(status)}; }

std::unique_ptr<KernelBackend> make_backend(const std::string& target, const Testbench& tb,
                                            const TestbenchCommand& command) {
  const model::SdkSource source = tb.source();
  if (target == "golden" || target == "ir")
    return make_sdk_thread_backend(source, target == "ir",
                                   std::chrono::milliseconds(command.timeout_s * 1000));
  if (target == "model")
    return make_sdk_model_backend(source, {command.clock_mhz, tb.depths, command.max_cycles});
  if (target == "pocl")
    return make_sdk_pocl_backend(source, std::chrono::milliseconds(command.timeout_s * 1000));
  throw std::invalid_argument(
      fmt::format("target {}: a testbench runs on golden, pocl, ir or model", target));
}

// aoc refuses a channel with two writers (and the other errors of `threefold check`): so do
// the builds, instead of running a program whose result depends on the build.
void refuse_what_check_refuses(const model::SdkSource& source) {
  model::SdkModule module = model::compile_sdk_source(source);
  model::prepare_for_hls(module);
  const std::vector<std::string> refusals = model::build_refusals(*module.module, module.program);
  if (refusals.empty()) return;
  for (const std::string& message : refusals) fmt::print(stderr, "error: {}\n", message);
  fmt::print(stderr, "{}: refused (see `threefold check`)\n", source.file.string());
  exit_with(VerifyStatus::error);
}

}  // namespace

void add_testbench_options(CLI::App& command, TestbenchCommand& options, const std::string& help) {
  command.add_option("--testbench", options.testbench, help)->check(CLI::ExistingFile);
  command
      .add_option("--timeout", options.timeout_s,
                  "Testbench on golden, pocl or ir: seconds before a run that has not ended is "
                  "stopped (exit 5)")
      ->default_str("60");
  command
      .add_option("--max-cycles", options.max_cycles,
                  "Testbench on the model: modelled cycles before a run that has not ended is "
                  "stopped (exit 5, naming the kernel and its loop); 0 for no limit")
      ->default_str("1000000000");
}

namespace {

// The report's document before the runs: the kernel file's estimate (from a module of its own:
// the estimator's passes change the IR), its source and the testbench.
nlohmann::json testbench_report(const Testbench& tb, const model::SdkSource& source,
                                const TestbenchCommand& command, bool verify) {
  model::SdkModule module = model::compile_sdk_source(source);
  const nlohmann::json estimate = report::estimate_json(
      model::estimate_sdk_module(tb.kernel_files.front().stem().string(), *module.module));
  nlohmann::json document = {
      {"kind", "testbench"},
      {"title", fmt::format("threefold {} --testbench {}", verify ? "verify" : "run",
                            command.testbench.filename().string())},
      {"summary", nlohmann::json::array()},
      {"estimates", nlohmann::json::array({estimate})},
      {"sources", report::kernel_sources(nlohmann::json::array({estimate}), tb.kernel_files)}};
  add_summary(document, "testbench", command.testbench.string());
  add_summary(document, "kernel file", tb.kernel_files.front().string());
  add_summary(document, "targets", fmt::format("{}", fmt::join(command.targets, ", ")));
  return document;
}

// A testbench's model run as a timing report's JSON: its cycles, kernels and channels (a
// testbench has no event stream: no rates, latencies or throughput timeline).
nlohmann::json testbench_timing_json(const Testbench& tb, const BackendResult& result) {
  model::TimingReport timing;
  timing.design = tb.kernel_files.front().stem().string();
  timing.clock_mhz = result.clock_mhz;
  timing.total_cycles = result.cycles;
  timing.kernels = result.kernel_stats;
  timing.channels = result.channel_stats;
  nlohmann::json json = model::timing_report_json(timing);
  for (const char* stream_figure :
       {"display_rate_ev_per_s", "kernel_event_rate_ev_per_s", "input_events", "device_events",
        "disparity_events", "timeline", "estimated_fmax_mhz", "board"})
    json.erase(stream_figure);
  return json;
}

}  // namespace

void run_testbench_command(const TestbenchCommand& command, bool verify) {
  Testbench tb = testbench::read_testbench(command.testbench);
  const model::SdkSource source = tb.source();
  const model::SdkModule parsed = model::compile_sdk_source(source);
  testbench::check_against_program(tb, parsed.program);
  refuse_what_check_refuses(source);
  // What the report will say (filled in as the runs go; written only with --report).
  nlohmann::json document;
  if (!command.report.path.empty()) document = testbench_report(tb, source, command, verify);
  // The report of a run that ends here: what ran, and how it ended.
  const auto report_ending = [&](const std::string& verdict, bool ok) {
    if (command.report.path.empty()) return;
    document["verdict"] = {{"text", verdict}, {"ok", ok}};
    write_report(command.report, document);
  };
  fmt::print("testbench {} ({} launch{}, kernel file {})\n", command.testbench.filename().string(),
             tb.launches.size(), tb.launches.size() == 1 ? "" : "es",
             tb.kernel_files.front().filename().string());

  std::vector<TestbenchRun> runs;
  nlohmann::json json = {{"testbench", command.testbench.string()},
                         {"targets", nlohmann::json::array()}};
  for (const std::string& target : command.targets) {
    std::unique_ptr<KernelBackend> backend = make_backend(target, tb, command);
    TestbenchRun run;
    try {
      run = testbench::run_testbench(tb, parsed.program, *backend, target);
    } catch (const runtime::DeadlockError& e) {
      fmt::print("{}: DEADLOCK\n{}\n", target, e.what());
      document["deadlock"] = {{"text", e.what()}, {"blocked", nlohmann::json::array()}};
      report_ending(target + ": deadlock", false);
      exit_with(VerifyStatus::deadlock);
    } catch (const model::DeadlockError& e) {
      fmt::print("{}: DEADLOCK\n{}", target, e.what());
      document["deadlock"] = model::deadlock_json(e);
      report_ending(target + ": deadlock", false);
      exit_with(VerifyStatus::deadlock);
    } catch (const model::RunawayError& e) {
      fmt::print("{}: TIMEOUT\n{}\n", target, e.what());
      add_summary(document, target + ": timeout", e.what());
      report_ending(target + ": timeout", false);
      exit_with(VerifyStatus::timeout);
    } catch (const runtime::TimeoutError& e) {
      fmt::print("{}: TIMEOUT\n{}\n", target, e.what());
      add_summary(document, target + ": timeout", e.what());
      report_ending(target + ": timeout", false);
      std::fflush(stdout);
      std::_Exit(int(VerifyStatus::timeout));  // a spinning kernel thread cannot be joined
    }
    fmt::print("{}: {}\n", target, run.execution_mode);
    add_summary(document, target, run.execution_mode);
    if (!command.report.path.empty()) {
      if (target == "model") {
        add_summary(
            document, "modelled",
            fmt::format("{} cycles at {:.1f} MHz = {:.3f} us", run.result.cycles,
                        run.result.clock_mhz, double(run.result.cycles) / run.result.clock_mhz));
        document["timings"] = {
            {{"label", command.testbench.filename().string() + " on the cycle model"},
             {"timing", testbench_timing_json(tb, run.result)}}};
      }
    }
    // Only what does not depend on the machine is printed (wall times go to --json): the
    // output is a golden file's. Fills on golden and ir depend on how threads interleave.
    if (target == "model") {
      fmt::print("  modelled         {} cycles at {:.1f} MHz = {:.3f} us\n", run.result.cycles,
                 run.result.clock_mhz, double(run.result.cycles) / run.result.clock_mhz);
      for (const auto& [channel, fill] : run.result.channel_max_fill)
        fmt::print("  channel {:<10} max fill {}\n", channel, fill);
    }
    for (const std::string& warning : run.result.warnings) fmt::print("  warning: {}\n", warning);
    nlohmann::json target_json = {{"target", target},
                                  {"execution_mode", run.execution_mode},
                                  {"wall_s", run.wall_s},
                                  {"warnings", run.result.warnings},
                                  {"channel_max_fill", run.result.channel_max_fill}};
    if (target == "model") {
      target_json["cycles"] = run.result.cycles;
      target_json["clock_mhz"] = run.result.clock_mhz;
    }
    for (const std::string& name : tb.compare) {
      const auto& bytes = run.buffers.at(name);
      const uint64_t hash =
          content_hash(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
      fmt::print("  buffer {:<11} {} bytes, hash {:016x}\n", name, bytes.size(), hash);
      target_json["buffers"][name] = fmt::format("{:016x}", hash);
    }
    json["targets"].push_back(target_json);
    runs.push_back(std::move(run));
  }

  for (const testbench::DumpSpec& dump : tb.dumps) {
    testbench::write_dump(tb, dump, runs.front().buffers.at(dump.buffer));
    fmt::print("wrote {} (buffer {}, {})\n", dump.file.string(), dump.buffer, runs.front().target);
  }
  const testbench::Verdict verdict = testbench::judge(tb, runs);
  for (const std::string& difference : verdict.differences) {
    fmt::print("difference: {}\n", difference);
    add_summary(document, "difference", difference);
  }
  const bool identical = verdict.identical();
  json["identical"] = identical;
  if (!command.json.empty()) {
    std::ofstream(command.json) << json.dump(2) << "\n";
    fmt::print("wrote {}\n", command.json.string());
  }
  if (verify || !tb.expected.empty())
    fmt::print("{}\n", identical ? fmt::format("verdict: {} bit-identical{}",
                                               fmt::join(command.targets, ", "),
                                               tb.expected.empty() ? "" : " and as expected")
                                 : std::string("verdict: DIFFERENCES (see above)"));
  report_ending(
      identical ? fmt::format("{} bit-identical", fmt::join(command.targets, ", ")) : "DIFFERENCES",
      identical);
  if (!identical) exit_with(verdict.status());
}

}  // namespace threefold::cli
