#include "estimator/cost_model.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "support/source_paths.hpp"

namespace threefold::model {
namespace {

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", path.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

// A figure is {"value": ..., "source": ...} or, inside "operations", a plain number.
double value_of(const nlohmann::json& j, const char* key, double fallback = 0) {
  if (!j.contains(key)) return fallback;
  const auto& v = j.at(key);
  return v.is_object() ? v.at("value").get<double>() : v.get<double>();
}

}  // namespace

Resources& Resources::operator+=(const Resources& o) {
  alms += o.alms;
  registers += o.registers;
  m20k_blocks += o.m20k_blocks;
  m20k_bits += o.m20k_bits;
  dsp_blocks += o.dsp_blocks;
  return *this;
}

const OperationCost& CostModel::op(const std::string& key) const {
  const auto it = operations.find(key);
  if (it == operations.end())
    throw std::runtime_error(fmt::format("cost model {} has no '{}'", name, key));
  return it->second;
}

CostModel CostModel::load(const std::filesystem::path& path) {
  const auto j = read_json(path);
  CostModel model;
  model.name = j.at("name").get<std::string>();
  for (const auto& [key, o] : j.at("operations").items()) {
    OperationCost c;
    c.latency_cycles = o.value("latency_cycles", 1);
    c.alms_per_bit = o.value("alms_per_bit", 0.0);
    c.alms_per_bit_per_stage = o.value("alms_per_bit_per_stage", 0.0);
    c.fixed_alms = o.value("alms", 0.0);
    c.fixed_registers = o.value("registers", 0.0);
    c.fixed_m20k_blocks = o.value("m20k_blocks", 0.0);
    c.dsp_per_27x27 = o.value("dsp_per_27x27", 0);
    c.delay_ns = o.value("delay_ns", 1.0);
    model.operations[key] = c;
  }
  model.kernel_control_alms = j.at("kernel_control").value("alms", 0.0);
  model.kernel_control_registers = j.at("kernel_control").value("registers", 0.0);
  model.argument_alms_per_bit = j.at("kernel_argument").value("alms_per_bit", 0.0);
  model.argument_registers_per_bit = j.at("kernel_argument").value("registers_per_bit", 0.0);
  model.memory_alms_per_bank_port = j.at("memory_interface").value("alms_per_bank_port", 0.0);
  model.memory_registers_per_bank_port =
      j.at("memory_interface").value("registers_per_bank_port", 0.0);
  model.fifo_control_alms = j.at("fifo_control").value("alms", 0.0);
  model.fifo_control_registers = j.at("fifo_control").value("registers", 0.0);
  if (j.contains("private_array_register_limit_bytes"))
    model.private_array_register_limit_bytes = value_of(j, "private_array_register_limit_bytes");
  model.routing_ns_per_fanout_doubling = value_of(j, "routing_ns_per_fanout_doubling");
  model.register_setup_ns = value_of(j, "register_setup_ns");
  return model;
}

Device Device::load(const std::filesystem::path& path) {
  const auto j = read_json(path);
  Device d;
  d.name = j.at("device").get<std::string>();
  d.alms = value_of(j, "alms");
  d.registers = value_of(j, "registers");
  d.m20k_blocks = value_of(j, "m20k_blocks");
  d.m20k_bits_per_block = value_of(j, "m20k_bits_per_block");
  d.dsp_blocks = value_of(j, "dsp_blocks");
  for (const auto& shape : j.at("m20k_shapes").at("value"))
    d.m20k_shapes.push_back({shape[0], shape[1]});
  d.register_fifo_max_bits = value_of(j, "register_fifo_max_bits");
  d.kernel_clock_limit_mhz = value_of(j, "kernel_clock_limit_mhz");
  const auto& bsp = j.at("board_support_package");
  d.board_support_package.alms = value_of(bsp, "alms");
  d.board_support_package.registers = value_of(bsp, "registers");
  d.board_support_package.m20k_blocks = value_of(bsp, "m20k_blocks");
  d.board_support_package.m20k_bits = d.board_support_package.m20k_blocks * d.m20k_bits_per_block;
  d.board_support_package.dsp_blocks = value_of(bsp, "dsp_blocks");
  return d;
}

std::filesystem::path model_data_dir() {
  if (const char* dir = std::getenv("THREEFOLD_SOURCE_DIR"))
    return std::filesystem::path(dir) / "model" / "data";
  return threefold_source_dir() / "model" / "data";
}

}  // namespace threefold::model
