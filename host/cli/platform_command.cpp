// threefold platform: how a host program finds the threefold OpenCL platform, its devices, and
// the OpenCL API it implements.
#include <fmt/format.h>

#include <cstdlib>

#include "cli/commands.hpp"
#include "platform/api_install.hpp"
#include "platform/platform_settings.hpp"

namespace threefold::cli {
namespace {

struct PlatformOptions {
  bool api = false;
  bool markdown = false;
};

void run_platform(const PlatformOptions& options) {
  const platform::PlatformSettings& s = platform::settings();
  if (options.api) {
    const std::vector<platform::ApiEntry> entries = platform::api_entries();
    const std::vector<platform::ApiEntry> extensions = platform::extension_entries();
    size_t supported = 0, extensions_supported = 0;
    for (const auto& e : entries) supported += e.supported;
    for (const auto& e : extensions) extensions_supported += e.supported;
    if (options.markdown) {
      fmt::print("| OpenCL function | golden device | model device |\n|---|---|---|\n");
      for (const auto& e : entries)
        if (e.supported) fmt::print("| `{}` | yes | yes |\n", e.name);
      for (const auto& e : extensions)
        if (e.supported) fmt::print("| `{}` (extension) | yes | yes |\n", e.name);
      fmt::print(
          "\n{} of the {} entries of the dispatch table; every other one returns "
          "CL_INVALID_OPERATION and names itself once on stderr. {} of the SDK's {} extension "
          "functions (clGetExtensionFunctionAddressForPlatform; the others answer NULL).\n",
          supported, entries.size(), extensions_supported, extensions.size());
      return;
    }
    for (const auto& e : entries)
      fmt::print("{:<48} {}\n", e.name, e.supported ? "golden, model" : "-");
    fmt::print("{} of {} entries supported (the same on both devices)\n", supported,
               entries.size());
    fmt::print("extension functions (clGetExtensionFunctionAddressForPlatform):\n");
    for (const auto& e : extensions)
      fmt::print("{:<48} {}\n", e.name, e.supported ? "golden, model" : "-");
    fmt::print("{} of {} extension functions supported\n", extensions_supported, extensions.size());
    return;
  }
  fmt::print("platform   {}\n", s.platform_name);
  fmt::print("loader     export OCL_ICD_VENDORS={}\n", THREEFOLD_ICD_DIR);
  fmt::print("devices    {} (THREEFOLD_DEVICES)\n", fmt::join(s.devices, ", "));
  fmt::print("board      {}: {} (THREEFOLD_BOARD)\n", s.board.name, s.board.description);
  fmt::print("report     {} (THREEFOLD_REPORT)\n",
             s.report_path.empty() ? "stderr only" : s.report_path);
  fmt::print(
      "binaries   threefold aoc KERNELS.cl -o KERNELS.aocx, then clCreateProgramWithBinary\n");
}

}  // namespace

void add_platform_command(CLI::App& app) {
  auto options = std::make_shared<PlatformOptions>();
  CLI::App* command = app.add_subcommand(
      "platform",
      "The threefold OpenCL platform: an ICD that runs an unmodified OpenCL host program's\n"
      "kernels on the golden build or on the cycle model of a board, timed. Prints how to\n"
      "point Debian's ICD loader at it and how it is set up (environment variables).\n"
      "Example: eval \"$(threefold platform | sed -n 's/^loader *//p')\"; ./my_host");
  command->add_flag("--api", options->api,
                    "List the dispatch table's OpenCL functions and which the platform implements");
  command->add_flag("--markdown", options->markdown,
                    "With --api: only the supported ones, as a "
                    "Markdown table");
  command->callback([options] { run_platform(*options); });
}

}  // namespace threefold::cli
