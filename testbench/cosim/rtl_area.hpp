#pragma once
// An independent area check (issue 7): the RTL synthesised by Debian's yosys
// (`synth_intel_alm -family cyclonev`: Cyclone V has Stratix V's ALM structure) beside the
// estimator's figures for the kernel and channel the RTL stands for.
#include <map>
#include <string>

#include "designs/design_config.hpp"

namespace threefold::cosim {

struct YosysCells {
  std::map<std::string, int> cells;  // MISTRAL_ALUT6 -> 10, MISTRAL_FF -> 17, ...
  int luts() const;                  // every MISTRAL_ALUT* and MISTRAL_NOT
  int flip_flops() const;
  int count(const std::string& cell) const;
};

// Synthesises `top` of `file` with the parameters given; throws with yosys's log on failure.
YosysCells synthesise(const std::string& file, const std::string& top,
                      const std::map<std::string, int>& parameters);

// Prints the table of yosys's and the estimator's figures for the level producer and the ca2p
// channel FIFO at the configuration's sensor size.
void print_area_comparison(const KernelConfig& config);

}  // namespace threefold::cosim
