#include "model_cycle/timing_report.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace threefold::model {

double TimingReport::display_rate() const {
  return total_cycles == 0 ? 0 : double(disparity_events) / modelled_s();
}

double TimingReport::kernel_event_rate() const {
  return kernel_active_cycles == 0 ? 0 : double(input_events) / seconds(kernel_active_cycles);
}

namespace {

std::string percent(uint64_t part, uint64_t whole) {
  return whole == 0 ? "-" : fmt::format("{:.1f}%", 100.0 * double(part) / double(whole));
}

// A fill histogram as the share of time at each fill, in at most eight buckets.
std::string histogram(const ChannelStats& c, uint64_t total) {
  const size_t levels = c.cycles_at_fill.size();
  const size_t buckets = std::min<size_t>(levels, 8);
  std::vector<std::string> parts;
  for (size_t b = 0; b < buckets; ++b) {
    const size_t lo = b * levels / buckets, hi = (b + 1) * levels / buckets - 1;
    uint64_t cycles = 0;
    for (size_t f = lo; f <= hi; ++f) cycles += c.cycles_at_fill[f];
    parts.push_back(lo == hi ? fmt::format("{}:{}", lo, percent(cycles, total))
                             : fmt::format("{}-{}:{}", lo, hi, percent(cycles, total)));
  }
  return fmt::format("{}", fmt::join(parts, " "));
}

}  // namespace

std::string format_timing_report(const TimingReport& r) {
  std::string s;
  s += fmt::format("timing (cycle model, {:.1f} MHz kernel clock{}, board {})\n", r.clock_mhz,
                   r.clock_mhz == r.estimated_fmax_mhz ? ": the estimated fmax" : "", r.board);
  s += fmt::format("  modelled time      {:.3f} ms ({} cycles)\n", r.modelled_s() * 1e3,
                   r.total_cycles);
  s += fmt::format("  display rate       {:.1f} kev/s (disparity events per modelled second)\n",
                   r.display_rate() / 1e3);
  s += fmt::format("  input rate         {:.1f} kev/s (input events per modelled second)\n",
                   r.total_cycles ? double(r.input_events) / r.modelled_s() / 1e3 : 0.0);
  s += fmt::format(
      "  kernel-only rate   {:.1f} kev/s (input events per second of kernel activity, "
      "{:.3f} ms)\n",
      r.kernel_event_rate() / 1e3, r.seconds(r.kernel_active_cycles) * 1e3);
  if (r.latency_max_cycles)
    s += fmt::format(
        "  latency            p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us (input "
        "event to disparity event)\n",
        r.seconds(*r.latency_p50_cycles) * 1e6, r.seconds(*r.latency_p99_cycles) * 1e6,
        r.seconds(*r.latency_max_cycles) * 1e6);
  s += "  host time\n";
  for (const auto& [what, cycles] : r.host_cycles)
    s += fmt::format("    {:<24} {:>10.3f} ms  {:>6}\n", what, r.seconds(cycles) * 1e3,
                     percent(cycles, r.total_cycles));
  s += fmt::format("  {:<28} {:>6} {:>14} {:>8} {:>8} {:>8}\n", "kernel", "calls", "busy cycles",
                   "busy", "stalled", "idle");
  for (const KernelStats& k : r.kernels) {
    const uint64_t stalled = k.stalled_cycles();
    const uint64_t idle = r.total_cycles - std::min(r.total_cycles, k.busy_cycles + stalled);
    s += fmt::format("  {:<28} {:>6} {:>14} {:>8} {:>8} {:>8}\n", k.name, k.invocations,
                     k.busy_cycles, percent(k.busy_cycles, r.total_cycles),
                     percent(stalled, r.total_cycles), percent(idle, r.total_cycles));
    for (const auto& [channel, cycles] : k.stalled_cycles_by_channel)
      if (cycles > 0) s += fmt::format("      stalled on {:<18} {:>12} cycles\n", channel, cycles);
  }
  for (const ChannelStats& c : r.channels)
    s += fmt::format(
        "  channel {:<12} depth {:>4}  writes {:>9}  max fill {:>4}/{}  time at fill: {}\n", c.name,
        c.depth, c.writes, c.max_fill, c.depth, histogram(c, r.total_cycles));
  for (const std::string& w : r.warnings) s += "  warning: " + w + "\n";
  return s;
}

nlohmann::json timing_report_json(const TimingReport& r) {
  nlohmann::json j = {{"design", r.design},
                      {"board", r.board},
                      {"clock_mhz", r.clock_mhz},
                      {"estimated_fmax_mhz", r.estimated_fmax_mhz},
                      {"total_cycles", r.total_cycles},
                      {"modelled_s", r.modelled_s()},
                      {"display_rate_ev_per_s", r.display_rate()},
                      {"kernel_event_rate_ev_per_s", r.kernel_event_rate()},
                      {"kernel_active_cycles", r.kernel_active_cycles},
                      {"input_events", r.input_events},
                      {"device_events", r.device_events},
                      {"disparity_events", r.disparity_events},
                      {"host_cycles", r.host_cycles},
                      {"warnings", r.warnings}};
  if (r.latency_max_cycles)
    j["latency_us"] = {{"p50", r.seconds(*r.latency_p50_cycles) * 1e6},
                       {"p99", r.seconds(*r.latency_p99_cycles) * 1e6},
                       {"max", r.seconds(*r.latency_max_cycles) * 1e6}};
  for (const KernelStats& k : r.kernels) {
    nlohmann::json kernel = {{"name", k.name},
                             {"invocations", k.invocations},
                             {"busy_cycles", k.busy_cycles},
                             {"stalled_cycles", k.stalled_cycles()},
                             {"stalled_cycles_by_channel", k.stalled_cycles_by_channel}};
    if (k.activity_bin_cycles > 0) {
      nlohmann::json busy = nlohmann::json::array(), stalled = nlohmann::json::array();
      for (const auto& [busy_cycles, stalled_cycles] : k.activity) {
        busy.push_back(busy_cycles);
        stalled.push_back(stalled_cycles);
      }
      kernel["activity"] = {{"bin_us", double(k.activity_bin_cycles) / r.clock_mhz},
                            {"bin_cycles", k.activity_bin_cycles},
                            {"busy_cycles", busy},
                            {"stalled_cycles", stalled}};
    }
    j["kernels"].push_back(std::move(kernel));
  }
  nlohmann::json timeline = {{"bin_us", r.timeline_bin_us},
                             {"start_us", nlohmann::json::array()},
                             {"input_events", nlohmann::json::array()},
                             {"disparity_events", nlohmann::json::array()}};
  for (const TimelineBin& b : r.timeline) {
    timeline["start_us"].push_back(b.start_us);
    timeline["input_events"].push_back(b.input_events);
    timeline["disparity_events"].push_back(b.disparity_events);
  }
  j["timeline"] = std::move(timeline);
  for (const ChannelStats& c : r.channels)
    j["channels"].push_back({{"name", c.name},
                             {"depth", c.depth},
                             {"writes", c.writes},
                             {"max_fill", c.max_fill},
                             {"cycles_at_fill", c.cycles_at_fill}});
  return j;
}

void write_timeline_csv(const std::filesystem::path& path, const TimingReport& r) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
  out << "start_us,input_events,disparity_events,display_rate_ev_per_s\n";
  for (const TimelineBin& b : r.timeline)
    out << fmt::format("{:.3f},{},{},{:.1f}\n", b.start_us, b.input_events, b.disparity_events,
                       double(b.disparity_events) / (r.timeline_bin_us * 1e-6));
}

}  // namespace threefold::model
