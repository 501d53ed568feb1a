#include "cosim/rtl_area.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "estimator/design_estimate.hpp"
#include "support/run_process.hpp"
#include "support/source_paths.hpp"

namespace threefold::cosim {

int YosysCells::count(const std::string& cell) const {
  const auto found = cells.find(cell);
  return found == cells.end() ? 0 : found->second;
}

int YosysCells::luts() const {
  int total = 0;
  for (const auto& [cell, n] : cells)
    if (cell.rfind("MISTRAL_ALUT", 0) == 0 || cell == "MISTRAL_NOT") total += n;
  return total;
}

int YosysCells::flip_flops() const { return count("MISTRAL_FF"); }

YosysCells synthesise(const std::string& file, const std::string& top,
                      const std::map<std::string, int>& parameters) {
  std::string chparam;
  for (const auto& [name, value] : parameters) chparam += fmt::format(" -set {} {}", name, value);
  const std::string script = fmt::format(
      "read_verilog -sv {0}; chparam{1} {2}; synth_intel_alm -family cyclonev -top {2}; stat", file,
      chparam, top);
  const std::vector<std::string> command{"yosys", "-p", script};
  const ProcessResult yosys = run_process(command);
  const std::string& text = yosys.output;
  if (!yosys.ok())
    throw std::runtime_error(fmt::format("yosys failed on {} ({}):\n{}\n{}", file,
                                         yosys.status_text(), command_line_text(command),
                                         text.substr(text.size() > 2000 ? text.size() - 2000 : 0)));
  // The last statistics block is the mapped design's.
  const size_t last = text.rfind("Number of cells:");
  if (last == std::string::npos) throw std::runtime_error("yosys printed no statistics");
  YosysCells result;
  const std::regex cell(R"(^\s+(MISTRAL_\w+)\s+(\d+)\s*$)");
  std::istringstream lines(text.substr(last));
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_match(line, m, cell)) result.cells[m[1]] = std::stoi(m[2]);
    if (line.find("End of script") != std::string::npos) break;
  }
  return result;
}

void print_area_comparison(const KernelConfig& config) {
  const auto rtl = threefold_source_dir() / "rtl";
  const auto& p = config.params;
  const YosysCells producer = synthesise((rtl / "level_producer.sv").string(), "level_producer",
                                         {{"IMG_W", p.width}, {"IMG_H", p.height}});
  const YosysCells fifo = synthesise((rtl / "channel_fifo.sv").string(), "channel_fifo",
                                     {{"WIDTH", 128}, {"DEPTH", config.ca2p_depth}});
  const model::DesignEstimate estimate = model::estimate_design("channels", config.defines());
  fmt::print(
      "area: the RTL through yosys (synth_intel_alm -family cyclonev) beside the Stratix V "
      "estimator ({}x{})\n",
      p.width, p.height);
  fmt::print("  {:<34} {:>8} {:>8} {:>8} {:>8}   {:<30} {:>8} {:>9} {:>6}\n", "RTL block", "LUTs",
             "FFs", "M10K", "MLAB", "estimator", "ALMs", "registers", "M20K");
  for (const auto& k : estimate.kernels) {
    if (k.name != "combinedPixelProducer") continue;
    fmt::print("  {:<34} {:>8} {:>8} {:>8} {:>8}   {:<30} {:>8.0f} {:>9.0f} {:>6.0f}\n",
               "level_producer.sv", producer.luts(), producer.flip_flops(),
               producer.count("MISTRAL_M10K"), producer.count("MISTRAL_MLAB"),
               "kernel combinedPixelProducer", k.total.alms, k.total.registers,
               k.total.m20k_blocks);
  }
  for (const auto& c : estimate.channels) {
    if (c.name != "ca2p") continue;
    fmt::print("  {:<34} {:>8} {:>8} {:>8} {:>8}   {:<30} {:>8.0f} {:>9.0f} {:>6.0f}\n",
               fmt::format("channel_fifo.sv (128 x {})", config.ca2p_depth), fifo.luts(),
               fifo.flip_flops(), fifo.count("MISTRAL_M10K"), fifo.count("MISTRAL_MLAB"),
               "channel ca2p (" + c.implementation + ")", c.resources.alms, c.resources.registers,
               c.resources.m20k_blocks);
  }
  fmt::print(
      "  yosys maps to LUTs (MISTRAL_ALUT*), not packed ALMs: an ALM holds one or two of them,\n"
      "  so ALMs lie between LUTs / 2 and LUTs. M10K is Cyclone V's block RAM (10 Kb) where\n"
      "  Stratix V has M20K (20 Kb); MLAB cells are LUT-RAM bits' columns.\n");
}

}  // namespace threefold::cosim
