#pragma once
// What every figure of the estimate is computed from: the cost model and the device (both read
// from model/data/*.json by cost_model.hpp) and the module's data layout (the widths of types).
// Internal to the estimator.
#include "estimator/cost_model.hpp"

namespace llvm {
class DataLayout;
}

namespace threefold::model::detail {

struct Analysis {
  const CostModel& costs;
  const Device& device;
  const llvm::DataLayout& layout;
};

}  // namespace threefold::model::detail
