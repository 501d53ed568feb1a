#pragma once
// The timing table a timed module carries (native/instrument.hpp): what the estimator said about
// each kernel's loops and where each channel call is.
#include <string>
#include <vector>

#include "native/instrument.hpp"

namespace threefold {
class SharedObject;
}

namespace threefold::model {

using NativeModule = threefold::SharedObject;

struct LoopTiming {
  std::string location;
  int ii = 1;
  int latency_cycles = 0;
};

struct LoopSite {
  std::string kernel, location;
};

struct KernelTiming {
  std::string name;
  int straight_line_latency_cycles = 0;
  std::vector<LoopTiming> loops;
};

struct TimingTable {
  std::string design;
  double fmax_mhz = 0;
  std::vector<ChannelSite> sites;
  std::vector<KernelTiming> kernels;
  std::vector<LoopSite> loop_sites;  // what tf_model_yield's argument indexes
  const KernelTiming& kernel(const std::string& name) const;
};

TimingTable read_timing_table(const NativeModule& module);

}  // namespace threefold::model
