#include "cycle/timing_table.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "native/native_module.hpp"

namespace threefold::model {

const KernelTiming& TimingTable::kernel(const std::string& name) const {
  for (const KernelTiming& k : kernels)
    if (k.name == name) return k;
  throw std::runtime_error(fmt::format("{}: no kernel {}", design, name));
}

TimingTable read_timing_table(const NativeModule& module) {
  const auto json =
      nlohmann::json::parse(static_cast<const char*>(module.symbol(timing_table_symbol)));
  TimingTable table;
  table.design = json.at("design");
  table.fmax_mhz = json.at("fmax_mhz");
  for (const auto& s : json.at("sites"))
    table.sites.push_back({s.at("kernel"), s.at("channel"), s.at("operation"), s.at("location"),
                           s.at("host_pipe").get<bool>()});
  for (const auto& l : json.value("loop_sites", nlohmann::json::array()))
    table.loop_sites.push_back({l.at("kernel"), l.at("location")});
  for (const auto& k : json.at("kernels")) {
    KernelTiming kernel{k.at("name"), k.at("straight_line_latency_cycles"), {}};
    if (k.contains("loops"))
      for (const auto& l : k.at("loops"))
        kernel.loops.push_back({l.at("location"), l.at("ii"), l.at("latency_cycles")});
    table.kernels.push_back(kernel);
  }
  return table;
}

}  // namespace threefold::model
