#pragma once
// The cycle model behind the launch seam for kernel files written through the portability header
// (the seed designs): the timed kernels in CycleSim, and the host program run as a simulated host
// (DESIGN 4.2): buffer transfers over PCIe and kernel launches at the board profile's cost, host
// pipes word by word, and the host's own work where the program reports it (HostClock).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "backends/kernel_backend.hpp"
#include "backends/portable_program.hpp"
#include "model_cycle/timing_report.hpp"

namespace threefold::model {

struct ModelOptions {
  std::string board = "de5net";              // a profile name or path
  std::vector<std::string> board_overrides;  // NAME=VALUE
  double clock_mhz = 0;                      // 0: the estimated fmax
  std::map<std::string, int> depths;         // channel name -> depth (overrides the source)
  std::filesystem::path waves;               // a VCD to write, or empty
  double timeline_bin_us = 1000;
};

class ModelBackend : public KernelBackend {
 public:
  // After the run: the report (input_events: the stream's size) and, if asked, the waveform.
  virtual TimingReport report(uint64_t input_events) const = 0;
  virtual void write_waves(const std::filesystem::path& path) const = 0;
};

std::unique_ptr<ModelBackend> make_model_backend(const PortableProgram& program,
                                                 const ModelOptions& options);

}  // namespace threefold::model
