#pragma once
// What `threefold run --target model` reports besides the events (DESIGN 4.2): modelled display
// rate, kernel-only rate, per-kernel busy / stalled / idle cycles, channel occupancy, latency
// percentiles, where the host's time went, and a throughput timeline.
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cycle/cycle_sim.hpp"

namespace threefold::model {

struct TimelineBin {
  double start_us = 0;
  uint64_t input_events = 0, disparity_events = 0;
};

struct TimingReport {
  std::string design, board;
  double clock_mhz = 0, estimated_fmax_mhz = 0;
  uint64_t total_cycles = 0;
  uint64_t kernel_active_cycles = 0;  // some kernel of the design running
  uint64_t input_events = 0, device_events = 0, disparity_events = 0;
  std::vector<KernelStats> kernels;
  std::vector<ChannelStats> channels;
  std::map<std::string, uint64_t> host_cycles;  // "PCIe to the board", "host work", ...
  std::optional<uint64_t> latency_p50_cycles, latency_p99_cycles, latency_max_cycles;
  double timeline_bin_us = 0;
  std::vector<TimelineBin> timeline;
  std::vector<std::string> warnings;

  double seconds(uint64_t cycles) const { return double(cycles) / (clock_mhz * 1e6); }
  double modelled_s() const { return seconds(total_cycles); }
  double display_rate() const;       // disparity events per modelled second
  double kernel_event_rate() const;  // input events per second of kernel activity
};

std::string format_timing_report(const TimingReport& report);
nlohmann::json timing_report_json(const TimingReport& report);
void write_timeline_csv(const std::filesystem::path& path, const TimingReport& report);

}  // namespace threefold::model
