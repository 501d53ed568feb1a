#pragma once
// How the threefold platform is set up, from the environment of the host program it runs in
// (a host program has no command line for it):
//   THREEFOLD_PLATFORM_NAME  the platform's name; default "Intel(R) FPGA SDK for OpenCL(TM)
//                            (threefold)", which host programs looking for the SDK's find
//   THREEFOLD_DEVICES        the devices and their order: "model,golden" (default), "golden", ...
//   THREEFOLD_BOARD          the model device's board profile: "de5net" (default) or a JSON file
//   THREEFOLD_REPORT         a JSON file for the model device's timing report (or a deadlock's)
//   THREEFOLD_QUIET=1        no report on stderr at the end (THREEFOLD_REPORT is still written)
//   THREEFOLD_TIMEOUT_S      the golden device's limit for one run of kernels (default 600)
#include <string>
#include <vector>

#include "cycle/board_profile.hpp"

namespace threefold::platform {

struct PlatformSettings {
  std::string platform_name;
  std::vector<std::string> devices;  // "model", "golden"
  model::BoardProfile board;
  std::string report_path;
  bool quiet = false;
  double golden_timeout_s = 600;
};

// Read once; a bad value is printed to stderr and its default used (a host program's
// clGetPlatformIDs has no way to report it).
const PlatformSettings& settings();

}  // namespace threefold::platform
