// threefold devices: the OpenCL device the pocl target runs on.
#include <fmt/format.h>

#include "cli/commands.hpp"
#include "pocl/opencl_device.hpp"

namespace threefold::cli {

void add_devices_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "devices",
      "Show the OpenCL device of the pocl target and its worker threads (kernels connected by\n"
      "channels run concurrently only with one thread each; PoCL takes POCL_MAX_PTHREAD_COUNT,\n"
      "which threefold sets to 4 unless the environment has it). Exit status 1 without one.");
  cmd->callback([] {
    const auto& device = OpenClDevice::instance();
    fmt::print("device          {}\n", device.name());
    fmt::print("worker threads  {}\n", device.compute_units());
    fmt::print("kernel cache    {}\n",
               std::getenv("POCL_CACHE_DIR") ? std::getenv("POCL_CACHE_DIR") : "(PoCL default)");
  });
}

}  // namespace threefold::cli
