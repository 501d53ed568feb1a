#include "estimator/design_estimate.hpp"

#include "frontend/kernel_ir.hpp"
#include "support/source_paths.hpp"

namespace threefold::model {

namespace {

CostModel load_costs(const std::string& cost_model) {
  const std::filesystem::path costs_path =
      cost_model.find('/') != std::string::npos || cost_model.ends_with(".json")
          ? std::filesystem::path(cost_model)
          : model_data_dir() / (cost_model + "_costs.json");
  return CostModel::load(costs_path);
}

Device load_device() { return Device::load(model_data_dir() / "device_5SGXEA7N2F45C2.json"); }

}  // namespace

DesignEstimate estimate_source(const std::filesystem::path& source, const std::string& name,
                               const std::map<std::string, std::string>& defines,
                               const std::string& cost_model) {
  KernelIr ir = compile_kernel_ir(source, defines);
  return estimate_module(name, *ir.module, load_costs(cost_model), load_device());
}

DesignEstimate estimate_sdk_module(const std::string& name, llvm::Module& module,
                                   const std::string& cost_model) {
  return estimate_module(name, module, load_costs(cost_model), load_device());
}

DesignEstimate estimate_design(const std::string& design,
                               const std::map<std::string, std::string>& defines,
                               const std::string& cost_model) {
  const auto source = threefold_source_dir() / "kernels" / "stereo" / (design + ".cl");
  return estimate_source(source, design, defines, cost_model);
}

}  // namespace threefold::model
