#pragma once
// A kernel's resources by source, in Quartus's units (ALMs, registers, M20K blocks and bits,
// DSPs): its operators, priced per operation by the cost model, plus its address arithmetic;
// the pipeline registers its schedule needs; its local memories and their ports; its load/store
// units; its channel endpoints; and its control and arguments. Internal to the estimator.
#include <map>
#include <string>
#include <vector>

#include "estimator/analysis.hpp"
#include "estimator/estimate.hpp"
#include "estimator/schedule.hpp"

namespace llvm {
class Function;
class LoopInfo;
}  // namespace llvm

namespace threefold::model::detail {

struct SourceResources {
  // KernelEstimate::by_source: "operators", "pipeline registers", "loop state", "local
  // memories", "load/store units", "global interconnect", "channel endpoints", "work-group
  // buffering", "kernel control".
  std::map<std::string, Resources> by_category;
  // KernelEstimate::by_line: what the operations of each "file:line" cost (operators, memory
  // ports, channel endpoints, LSUs, the pipeline registers their results need).
  std::map<std::string, Resources> by_line;
};

SourceResources resources_by_source(const llvm::Function& f, const llvm::LoopInfo& loops,
                                    const KernelSchedule& schedule,
                                    const std::vector<MemoryEstimate>& memories,
                                    const std::vector<LsuEstimate>& lsus, const Analysis& a);

// The ALMs that hold only registers: the registers of `total` beyond those its logic ALMs keep
// (Device::registers_per_logic_alm each), packed as densely as the device allows (registers per
// ALM); 0 when the logic holds them all.
double register_only_alms(const Resources& total, const Analysis& a);

}  // namespace threefold::model::detail
