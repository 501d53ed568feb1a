#pragma once
// What kind of pipeline a kernel is, from the facts the front end attached to it
// (frontend/sdk_hls.hpp): single-work-item or NDRange, its SIMD lanes, its work-group size and
// the local memory behind each __local pointer argument, with the SDK's defaults from the cost
// model where the kernel gives none. Internal to the estimator.
#include <cstdint>
#include <vector>

namespace llvm {
class Argument;
class Function;
}  // namespace llvm

namespace threefold::model {
struct CostModel;
}

namespace threefold::model::detail {

struct KernelShape {
  bool ndrange = false;
  int simd_work_items = 1;  // the datapath's copies: 1 for a single-work-item kernel
  uint64_t work_group_size = 1;
  bool work_group_size_given = false;
  double scheduler_target_fmax_mhz = 0;  // scheduler_target_fmax_mhz(N); 0: the device's default
  std::vector<uint64_t> local_mem_size_bytes;  // per argument
  uint64_t local_bytes_of(const llvm::Argument& arg) const;
};

KernelShape kernel_shape(const llvm::Function& kernel, const CostModel& costs);

}  // namespace threefold::model::detail
