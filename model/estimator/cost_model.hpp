#pragma once
// Device facts and per-operation costs, read from data files (model/data/*.json), never code.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace threefold::model {

struct OperationCost {
  int latency_cycles = 1;
  double alms_per_bit = 0;
  double alms_per_bit_per_stage = 0;  // variable shifts
  double fixed_alms = 0, fixed_registers = 0, fixed_m20k_blocks = 0;
  int dsp_per_27x27 = 0;
  double delay_ns = 1;
};

struct CostModel {
  std::string name;
  std::map<std::string, OperationCost> operations;  // add, compare, logic, ..., channel_write
  double kernel_control_alms = 0, kernel_control_registers = 0;
  double argument_alms_per_bit = 0, argument_registers_per_bit = 0;
  double memory_alms_per_bank_port = 0, memory_registers_per_bank_port = 0;
  double fifo_control_alms = 0, fifo_control_registers = 0;
  // A dynamically indexed private array larger than this is an on-chip memory, not registers.
  double private_array_register_limit_bytes = 64;
  double routing_ns_per_fanout_doubling = 0;
  double register_setup_ns = 0;
  const OperationCost& op(const std::string& name) const;
  static CostModel load(const std::filesystem::path& path);
};

struct Resources {
  double alms = 0, registers = 0, m20k_blocks = 0, m20k_bits = 0, dsp_blocks = 0;
  Resources& operator+=(const Resources& other);
};

struct Device {
  std::string name;
  double alms = 0, registers = 0, m20k_blocks = 0, m20k_bits_per_block = 0, dsp_blocks = 0;
  std::vector<std::array<int, 2>> m20k_shapes;  // depth, width
  double register_fifo_max_bits = 0;
  double kernel_clock_limit_mhz = 0;
  Resources board_support_package;
  static Device load(const std::filesystem::path& path);
};

// model/data under the source tree ($THREEFOLD_SOURCE_DIR overrides).
std::filesystem::path model_data_dir();

}  // namespace threefold::model
