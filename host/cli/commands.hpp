#pragma once
// Each subcommand registers itself on the application; main() only dispatches.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace threefold::cli {

// Thrown by a command that finished its report but must end with a non-zero status.
struct ExitStatus {
  int status;
};

void add_info_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_sim_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_verify_command(CLI::App& app);
void add_devices_command(CLI::App& app);
void add_estimate_command(CLI::App& app);
void add_depths_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_aoc_command(CLI::App& app);
void add_platform_command(CLI::App& app);

// argv with aoc's one-dash long options (-board=NAME) turned into the CLI's, for `aoc`.
std::vector<std::string> aoc_style_arguments(int argc, char** argv);

}  // namespace threefold::cli
