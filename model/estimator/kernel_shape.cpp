// A kernel's shape (kernel_shape.hpp) from its function metadata and, for what the kernel does
// not say, the SDK defaults of the cost model (model/data/*_costs.json).
#include "estimator/kernel_shape.hpp"

#include <llvm/IR/Constants.h>
#include <llvm/IR/Function.h>
#include <llvm/IR/Metadata.h>

#include <optional>

#include "estimator/cost_model.hpp"
#include "frontend/sdk_hls.hpp"

namespace threefold::model::detail {

namespace {

std::optional<uint64_t> integer_operand(const llvm::MDNode* node, unsigned i) {
  if (!node || i >= node->getNumOperands()) return std::nullopt;
  if (auto* c = llvm::mdconst::dyn_extract<llvm::ConstantInt>(node->getOperand(i)))
    return c->getZExtValue();
  return std::nullopt;
}

}  // namespace

uint64_t KernelShape::local_bytes_of(const llvm::Argument& arg) const {
  return arg.getArgNo() < local_mem_size_bytes.size() ? local_mem_size_bytes[arg.getArgNo()] : 0;
}

KernelShape kernel_shape(const llvm::Function& kernel, const CostModel& costs) {
  KernelShape shape;
  shape.ndrange = kernel.getMetadata(kernel_ndrange_metadata) != nullptr;
  if (auto simd = integer_operand(kernel.getMetadata(kernel_simd_metadata), 0);
      simd && shape.ndrange)
    shape.simd_work_items = int(*simd);
  if (auto size = integer_operand(kernel.getMetadata(kernel_work_group_size_metadata), 0)) {
    shape.work_group_size = *size;
    shape.work_group_size_given = true;
  } else if (shape.ndrange) {
    shape.work_group_size = uint64_t(costs.default_work_group_size);
  }
  if (auto mhz = integer_operand(kernel.getMetadata(kernel_target_fmax_metadata), 0))
    shape.scheduler_target_fmax_mhz = double(*mhz);
  const llvm::MDNode* sizes = kernel.getMetadata(kernel_local_mem_size_metadata);
  for (unsigned i = 0; i < kernel.arg_size(); ++i) {
    const uint64_t given = integer_operand(sizes, i).value_or(0);
    shape.local_mem_size_bytes.push_back(given > 0 ? given
                                                   : uint64_t(costs.default_local_mem_size_bytes));
  }
  return shape;
}

}  // namespace threefold::model::detail
