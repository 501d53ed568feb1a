#pragma once
// `run --testbench` and `verify --testbench`: a testbench file's kernels on one or several
// builds (golden, ir, model), through the launch seam.
#include <filesystem>
#include <string>
#include <vector>

namespace threefold::cli {

struct TestbenchCommand {
  std::filesystem::path testbench;
  std::vector<std::string> targets;  // run: one; verify: the first is the base
  int timeout_s = 60;                // golden and ir: a run still going after this is a timeout
  double clock_mhz = 0;              // model: 0 for the estimated fmax
  std::filesystem::path json;
};

// Named exit statuses of these commands (main maps other errors to 1, usage to 2).
enum class TestbenchStatus : int { ok = 0, error = 1, different = 3, deadlock = 4, timeout = 5 };

// Prints the report; throws ExitStatus for a status other than ok.
void run_testbench_command(const TestbenchCommand& command, bool verify);

}  // namespace threefold::cli
