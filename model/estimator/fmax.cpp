// The clock estimate (fmax.hpp), from the cost model's delay per operation, routing delay per
// doubling of fanout and register setup (model/data/*_costs.json), the board's kernel clock
// limit and the device's derating for utilisation and interconnect width
// (model/data/device_*.json, where the derating's basis is given).
#include "estimator/fmax.hpp"

#include <fmt/format.h>
#include <llvm/IR/Function.h>
#include <llvm/IR/Instruction.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>

#include "estimator/ir_facts.hpp"
#include "estimator/ir_queries.hpp"
#include "frontend/debug_location.hpp"

namespace threefold::model::detail {

namespace {

constexpr const char* clock_limit_reason = "the board's kernel clock limit";

size_t fanout_of(const llvm::Instruction& inst) {
  return std::max<size_t>(1, std::distance(inst.user_begin(), inst.user_end()));
}

double delay_ns(const llvm::Instruction& inst, const OperationCost& cost, const Analysis& a) {
  return cost.delay_ns +
         a.costs.routing_ns_per_fanout_doubling * std::log2(double(fanout_of(inst)));
}

struct Stage {
  double ns = 0;
  std::string what;  // the operation, where, its width and fanout
};

// The slowest stage: an operation's delay, its fanout's routing and the register setup; the first
// of the slowest.
Stage slowest_stage(const llvm::Function& f, const Analysis& a) {
  Stage worst;
  for (const llvm::BasicBlock& block : f) {
    for (const llvm::Instruction& inst : block) {
      const std::string cls = op_class(inst);
      const OperationCost* cost = cls.empty() ? nullptr : a.costs.find(cls);
      if (!cost) continue;  // nothing, or unmodelled
      const double stage_ns = delay_ns(inst, *cost, a) + a.costs.register_setup_ns;
      if (stage_ns > worst.ns) {
        worst.ns = stage_ns;
        worst.what =
            fmt::format("{} at {} ({} bits, fanout {})", cls, location_of(inst.getDebugLoc()),
                        operation_bits(inst, a.layout), fanout_of(inst));
      }
    }
  }
  return worst;
}

}  // namespace

double operation_delay_ns(const llvm::Instruction& inst, const Analysis& a) {
  const std::string cls = op_class(inst);
  const OperationCost* cost = cls.empty() ? nullptr : a.costs.find(cls);
  return cost ? delay_ns(inst, *cost, a) : 0;
}

void estimate_kernel_fmax(const llvm::Function& f, const Analysis& a, KernelEstimate& k) {
  const Stage worst = slowest_stage(f, a);
  const double limit = a.device.kernel_clock_limit_mhz;
  const double stage_fmax = worst.ns > 0 ? 1000.0 / worst.ns : limit;
  if (stage_fmax < limit) {
    k.fmax_mhz = stage_fmax;
    k.fmax_reason = "slowest stage: " + worst.what;
  } else {
    k.fmax_mhz = limit;
    k.fmax_reason = clock_limit_reason;
  }
  for (const LoopEstimate& loop : k.loops)
    if (loop.recurrence_fmax_mhz && *loop.recurrence_fmax_mhz < k.fmax_mhz) {
      k.fmax_mhz = *loop.recurrence_fmax_mhz;
      k.fmax_reason = loop.recurrence_fmax_reason;
    }
}

void estimate_design_fmax(const Device& device, DesignEstimate& d) {
  d.fmax_mhz = device.kernel_clock_limit_mhz;
  d.fmax_reason = clock_limit_reason;
  for (const auto& k : d.kernels)
    if (k.fmax_mhz < d.fmax_mhz) {
      d.fmax_mhz = k.fmax_mhz;
      d.fmax_reason = k.name + ": " + k.fmax_reason;
    }
  // Derated for a crowded device and a wide global interconnect (model/data/device_*.json).
  const auto& derating = device.fmax_derating;
  const double utilisation = d.total.alms / device.alms;
  size_t lsus = 0;
  for (const auto& k : d.kernels) lsus += k.lsus.size();
  const double utilisation_loss = derating.loss_per_utilisation_above_knee *
                                  std::max(0.0, utilisation - derating.logic_utilisation_knee);
  const double interconnect_loss =
      double(lsus) > derating.lsus_without_loss
          ? derating.loss_per_lsu_doubling * std::log2(double(lsus) / derating.lsus_without_loss)
          : 0.0;
  const double loss = std::min(0.9, utilisation_loss + interconnect_loss);
  if (loss <= 0) return;
  d.fmax_mhz *= 1 - loss;
  d.fmax_reason += fmt::format(
      "; derated {:.1f}% ({:.0f}% of the ALMs used, {} LSUs on the "
      "global interconnect)",
      100 * loss, 100 * utilisation, lsus);
}

}  // namespace threefold::model::detail
