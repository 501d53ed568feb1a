#pragma once
// The model build of the seed designs: their timed kernels in the cycle model, and their host
// program modelled around them (DESIGN 4.2): per packet, the input over PCIe, the launches, the
// kernels in time, the output buffer back over PCIe, then the host's own work on what came back
// (level production and disparity, at the board profile's cost per event). Host pipes stream
// word by word from one host thread while another drains the output pipe.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "backends/design_kernels.hpp"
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

class ModelKernels;
std::unique_ptr<ModelKernels> make_model_kernels(Design design, const KernelConfig& config,
                                                 const ModelOptions& options);

class ModelKernels : public DesignKernels {
 public:
  // After the run: the report (input_events: the stream's size) and, if asked, the waveform.
  virtual TimingReport report(uint64_t input_events) const = 0;
  virtual void write_waves(const std::filesystem::path& path) const = 0;
};

}  // namespace threefold::model
