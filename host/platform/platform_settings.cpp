#include "platform/platform_settings.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <sstream>

namespace threefold::platform {
namespace {

std::string environment(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value && *value ? value : fallback;
}

PlatformSettings read_settings() {
  PlatformSettings s;
  s.platform_name =
      environment("THREEFOLD_PLATFORM_NAME", "Intel(R) FPGA SDK for OpenCL(TM) (threefold)");
  std::stringstream devices(environment("THREEFOLD_DEVICES", "model,golden"));
  for (std::string name; std::getline(devices, name, ',');) {
    if (name == "model" || name == "golden")
      s.devices.push_back(name);
    else
      fmt::print(stderr, "threefold platform: THREEFOLD_DEVICES: no device '{}' (model, golden)\n",
                 name);
  }
  if (s.devices.empty()) s.devices = {"model", "golden"};
  const std::string board = environment("THREEFOLD_BOARD", "de5net");
  try {
    s.board = model::BoardProfile::load(board);
  } catch (const std::exception& e) {
    fmt::print(stderr, "threefold platform: THREEFOLD_BOARD={}: {}; using de5net\n", board,
               e.what());
    s.board = model::BoardProfile::load("de5net");
  }
  s.report_path = environment("THREEFOLD_REPORT", "");
  s.quiet = environment("THREEFOLD_QUIET", "0") != "0";
  const std::string timeout = environment("THREEFOLD_TIMEOUT_S", "600");
  try {
    s.golden_timeout_s = std::stod(timeout);
  } catch (const std::exception&) {
    fmt::print(stderr, "threefold platform: THREEFOLD_TIMEOUT_S={} is not a number; using 600\n",
               timeout);
  }
  return s;
}

}  // namespace

const PlatformSettings& settings() {
  static const PlatformSettings s = read_settings();
  return s;
}

}  // namespace threefold::platform
