// threefold: one OpenCL kernel source, three builds, one verdict.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cycle/cycle_sim.hpp"
#include "io/stream_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "threefold: an HLS-style cycle model and kernel verifier for event-camera stereo on FPGAs.\n"
      "The same OpenCL kernel source is built as golden C++, as OpenCL (PoCL), and from its LLVM\n"
      "IR as a Stratix V estimate and a SystemC cycle model; subcommands read event streams,\n"
      "simulate scenes, run designs, compare builds, estimate them and size their channels.\n"
      "Exit status: 0 success, 1 error, 2 bad command line, 3 builds differ (verify), 4 the cycle\n"
      "model deadlocked."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "threefold 0.1.0");
  threefold::cli::add_info_command(app);
  threefold::cli::add_convert_command(app);
  threefold::cli::add_sim_command(app);
  threefold::cli::add_run_command(app);
  threefold::cli::add_eval_command(app);
  threefold::cli::add_render_command(app);
  threefold::cli::add_verify_command(app);
  threefold::cli::add_devices_command(app);
  threefold::cli::add_estimate_command(app);
  threefold::cli::add_depths_command(app);
  threefold::cli::add_check_command(app);
  threefold::cli::add_sweep_command(app);
  threefold::cli::add_aoc_command(app);
  threefold::cli::add_platform_command(app);
  try {
    std::vector<std::string> args = threefold::cli::aoc_style_arguments(argc, argv);
    args.erase(args.begin());                // the program's name
    std::reverse(args.begin(), args.end());  // CLI11 takes them last first
    app.parse(std::move(args));
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const threefold::cli::ExitStatus& e) {
    return e.status;
  } catch (const threefold::model::DeadlockError& e) {
    fmt::print(stderr, "threefold: {}", e.what());
    return threefold::cli::deadlock_exit_status;
  } catch (const threefold::StreamError& e) {
    fmt::print(stderr, "threefold: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "threefold: {}\n", e.what());
    return 1;
  }
  return 0;
}
