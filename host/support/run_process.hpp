#pragma once
// The one way threefold runs an external tool (g++, gcc, clang-15, llc-15, vcd2fst, yosys): the
// program and its arguments as a vector, started with posix_spawnp, no shell in between, so a
// path holding quotes, spaces, `$(...)` or backticks is only ever a path.
#include <string>
#include <vector>

namespace threefold {

struct ProcessResult {
  // The program's exit status; 128 + N when signal N killed it.
  int exit_status = 0;
  // 0, or the signal that killed the program.
  int signal = 0;
  // What it wrote to stdout and stderr, interleaved as written.
  std::string output;

  bool ok() const { return exit_status == 0; }
  // "exit status N" or "killed by signal N (NAME)".
  std::string status_text() const;
};

// Runs argv[0] (looked up in PATH) with the arguments argv[1...], stdin from /dev/null, stdout
// and stderr captured, and waits for it. Throws std::runtime_error "cannot start PROGRAM: REASON"
// when it cannot be started (not found, not executable), std::invalid_argument on an empty argv.
ProcessResult run_process(const std::vector<std::string>& argv);

// argv joined with spaces, for messages only (never run).
std::string command_line_text(const std::vector<std::string>& argv);

// Runs a build tool, argv[0] with the arguments argv[1...] and no shell (run_process);
// std::runtime_error "WHAT failed:\nCOMMAND\nOUTPUT" when it fails ("WHAT failed (killed by signal
// N ...):" when a signal ended it, "WHAT failed: cannot start PROGRAM: ..." when it cannot be
// started), COMMAND being argv joined with spaces.
void run_tool(const std::string& what, const std::vector<std::string>& argv);

}  // namespace threefold
