#include "estimator/design_estimate.hpp"

#include "frontend/kernel_ir.hpp"
#include "golden/golden_library.hpp"

namespace threefold::model {

DesignEstimate estimate_source(const std::filesystem::path& source, const std::string& name,
                               const std::map<std::string, std::string>& defines,
                               const std::string& cost_model) {
  const auto data = model_data_dir();
  const std::filesystem::path costs_path =
      cost_model.find('/') != std::string::npos || cost_model.ends_with(".json")
          ? std::filesystem::path(cost_model)
          : data / (cost_model + "_costs.json");
  const CostModel costs = CostModel::load(costs_path);
  const Device device = Device::load(data / "device_5SGXEA7N2F45C2.json");
  KernelIr ir = compile_kernel_ir(source, defines);
  return estimate_module(name, *ir.module, costs, device);
}

DesignEstimate estimate_design(const std::string& design, const KernelConfig& config,
                               const std::string& cost_model) {
  const auto source = threefold_source_dir() / "kernels" / "stereo" / (design + ".cl");
  return estimate_source(source, design, config.defines(), cost_model);
}

}  // namespace threefold::model
