#pragma once
// `run --testbench` and `verify --testbench`: a testbench file's kernels on one or several
// builds (golden, ir, model), through the launch seam.
#include <CLI/CLI.hpp>

#include "cli/report_option.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace threefold::cli {

struct TestbenchCommand {
  std::filesystem::path testbench;
  std::vector<std::string> targets;     // run: one; verify: the first is the base
  int timeout_s = 60;                   // golden and ir: a run still going after this is a timeout
  double clock_mhz = 0;                 // model: 0 for the estimated fmax
  uint64_t max_cycles = 1'000'000'000;  // model: a run still going after this many cycles ends
  std::filesystem::path json;
  ReportOptions report;  // --report FILE.html of run and verify
};

// --testbench (described by `help`), --timeout and --max-cycles.
void add_testbench_options(CLI::App& command, TestbenchCommand& options, const std::string& help);

// Prints the report; throws ExitStatus with a testbench::VerifyStatus other than identical.
void run_testbench_command(const TestbenchCommand& command, bool verify);

}  // namespace threefold::cli
