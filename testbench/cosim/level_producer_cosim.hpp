#pragma once
// RTL co-simulation of the `channels` design (DESIGN 4.4): the cycle model of combinedAggregator
// from the real kernel file writes the ca2p channel; an adapter clocked at the kernel clock moves
// each value onto the valid/ready ports of the verilated level producer (rtl/level_producer.sv)
// and collects its level events. One co-simulation per process: the RTL is a SystemC module,
// built before the simulation starts.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "designs/design_config.hpp"
#include "stereo/software_pipeline.hpp"

namespace threefold::cosim {

struct CosimOptions {
  KernelConfig config;
  int issue_interval = 1;       // the RTL's II (its design point is 1)
  std::filesystem::path waves;  // FST of the RTL's signals, or empty
  // Called after each packet with the packets done and their total (progress on long runs).
  std::function<void(uint64_t done, uint64_t total)> packet_done;
};

struct CosimResult {
  std::vector<PixelEvent> level_events;  // in output order, as the kernel's out buffer
  uint64_t packets = 0;
  uint64_t total_cycles = 0;        // the whole co-simulation, in kernel clock cycles
  uint64_t rtl_clocked_cycles = 0;  // cycles the adapter clocked the RTL (it skips idle ones)
  uint64_t rtl_clear_cycles = 0;    // zeroing the frames (the kernel's initialize loop)
  uint64_t rtl_busy_cycles = 0;     // cycles with a packet offered or inside the RTL
  uint64_t rtl_accepted = 0;        // packets taken, end packets included
  double clock_mhz = 0;
  double wall_s = 0;
  std::string rtl_model;  // the verilated module used
};

// Throws std::runtime_error when the sensor size has no verilated level producer.
CosimResult run_level_producer_cosim(std::span<const Event> events, const CosimOptions& options);

}  // namespace threefold::cosim
