// A kernel's resources by source (resources.hpp), from the cost model's figures per operation
// and per bit, kernel control, kernel arguments and memory ports (model/data/*_costs.json), the
// device's bits per M20K block (model/data/device_*.json), the kernel's loop schedules
// (schedule.hpp) and its local memories (memories.hpp).
#include "estimator/resources.hpp"

#include <llvm/Analysis/LoopInfo.h>
#include <llvm/IR/Instructions.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <utility>

#include "estimator/addresses.hpp"
#include "estimator/ir_facts.hpp"
#include "estimator/ir_queries.hpp"
#include "frontend/debug_location.hpp"

namespace threefold::model::detail {

namespace {

// One operation from the cost model: fixed figures plus ALMs per bit (and per shift stage), DSPs
// per 27x27 multiplier.
Resources operator_cost(const llvm::Instruction& inst, const Analysis& a) {
  Resources r;
  const std::string cls = op_class(inst);
  if (cls.empty()) return r;
  const OperationCost& c = a.costs.op(cls);
  const int bits = operation_bits(inst, a.layout);
  r.alms = c.fixed_alms + c.alms_per_bit * bits;
  if (c.alms_per_bit_per_stage > 0)
    r.alms += c.alms_per_bit_per_stage * bits * std::ceil(std::log2(std::max(2, bits)));
  r.registers = c.fixed_registers;
  r.m20k_blocks = c.fixed_m20k_blocks;
  r.m20k_bits = c.fixed_m20k_blocks * a.device.m20k_bits_per_block;
  if (c.dsp_per_27x27 > 0) r.dsp_blocks = c.dsp_per_27x27 * std::ceil(bits / 27.0);
  return r;
}

// Accesses of one iteration to adjacent words of one buffer share one wide LSU: one per loop
// level, buffer, direction and address form.
using LsuGroups = std::set<std::tuple<const llvm::Loop*, const llvm::Value*, std::string,
                                      std::map<const llvm::Value*, int64_t>>>;

struct OperationResources {
  Resources operators, local_ports, channel_ends;
  LsuGroups lsu_groups;
  std::map<LsuGroups::value_type, std::string> lsu_lines;  // a group's first access
};

// "file:line" of an instruction, or what its line is unknown as.
std::string line_of(const llvm::Instruction& inst) {
  const std::string location = location_of(inst.getDebugLoc());
  return location == "?" ? "(no line)" : location;
}

OperationResources price_operations(const llvm::Function& f, const llvm::LoopInfo& loops,
                                    const Analysis& a, std::map<std::string, Resources>& by_line) {
  OperationResources o;
  for (const llvm::BasicBlock& block : f) {
    for (const llvm::Instruction& inst : block) {
      const std::string cls = op_class(inst);
      if (cls.empty()) continue;
      const Resources r = operator_cost(inst, a);
      if (cls == "global_load" || cls == "global_store") {
        const LsuGroups::value_type group{loops.getLoopFor(inst.getParent()),
                                          memory_access(inst)->object, cls, address_of(inst).terms};
        o.lsu_groups.insert(group);
        o.lsu_lines.try_emplace(group, line_of(inst));
        continue;
      }
      by_line[line_of(inst)] += r;
      if (cls == "local_load" || cls == "local_store")
        o.local_ports += r;
      else if (is_channel_class(cls))
        o.channel_ends += r;
      else
        o.operators += r;
    }
  }
  return o;
}

// Address arithmetic: per distinct linear form of a loop level, one adder per extra term and per
// constant multiplier that is not a power of two.
Resources address_arithmetic(const llvm::Function& f, const llvm::LoopInfo& loops,
                             const Analysis& a) {
  Resources addresses;
  std::set<std::pair<const llvm::Loop*, std::map<const llvm::Value*, int64_t>>> forms;
  for (const llvm::BasicBlock& block : f)
    for (const llvm::Instruction& inst : block)
      if (memory_access(inst)) forms.insert({loops.getLoopFor(&block), address_of(inst).terms});
  for (const auto& [level, terms] : forms) {
    double adders = terms.empty() ? 0 : double(terms.size()) - 1;
    for (const auto& [term, coefficient] : terms)
      if (coefficient != 1 && (coefficient & (coefficient - 1)) != 0) adders += 1;
    addresses.alms += adders * 32 * a.costs.op("add").alms_per_bit;
  }
  return addresses;
}

Resources load_store_units(const OperationResources& o, const Analysis& a,
                           std::map<std::string, Resources>& by_line) {
  Resources units;
  for (const auto& group : o.lsu_groups) {
    const OperationCost& c = a.costs.op(std::get<2>(group));
    const Resources unit{c.fixed_alms, c.fixed_registers, c.fixed_m20k_blocks,
                         c.fixed_m20k_blocks * a.device.m20k_bits_per_block, 0};
    units += unit;
    by_line[o.lsu_lines.at(group)] += unit;
  }
  return units;
}

// The registers of one level's values held across stages: one stage for a multi-cycle result
// (an M20K read is registered inside the block), one per stage until its last use.
void add_pipeline_registers(const LevelSchedule& s, const Analysis& a, Resources& pipeline,
                            std::map<std::string, Resources>& by_line) {
  for (const llvm::Instruction* inst : s.order) {
    const int bits = bits_of(inst->getType(), a.layout);
    if (bits == 0) continue;
    int last_use = s.finish.at(inst);
    for (const llvm::User* user : inst->users())
      if (auto* u = llvm::dyn_cast<llvm::Instruction>(user); u && s.start.count(u))
        last_use = std::max(last_use, s.start.at(u));
    const bool registered_in_block = op_class(*inst) == "local_load";
    const int stages =
        (latency_of(*inst, a) > 0 && !registered_in_block ? 1 : 0) + (last_use - s.finish.at(inst));
    pipeline.registers += double(bits) * stages;
    by_line[line_of(*inst)].registers += double(bits) * stages;
  }
}

Resources pipeline_registers(const KernelSchedule& schedule, const Analysis& a,
                             std::map<std::string, Resources>& by_line) {
  Resources pipeline;
  add_pipeline_registers(schedule.straight_line, a, pipeline, by_line);
  for (const LevelSchedule& s : schedule.loops) add_pipeline_registers(s, a, pipeline, by_line);
  return pipeline;
}

Resources kernel_control(const llvm::Function& f, const Analysis& a) {
  Resources control;
  control.alms = a.costs.kernel_control_alms;
  control.registers = a.costs.kernel_control_registers;
  for (const llvm::Argument& arg : f.args()) {
    control.alms += a.costs.argument_alms_per_bit * bits_of(arg.getType(), a.layout);
    control.registers += a.costs.argument_registers_per_bit * bits_of(arg.getType(), a.layout);
  }
  return control;
}

Resources local_memories(const std::vector<MemoryEstimate>& memories, const Resources& ports) {
  Resources total;
  for (const MemoryEstimate& m : memories) total += m.resources;
  total += ports;
  return total;
}

}  // namespace

SourceResources resources_by_source(const llvm::Function& f, const llvm::LoopInfo& loops,
                                    const KernelSchedule& schedule,
                                    const std::vector<MemoryEstimate>& memories,
                                    const Analysis& a) {
  SourceResources s;
  OperationResources o = price_operations(f, loops, a, s.by_line);
  o.operators += address_arithmetic(f, loops, a);
  s.by_category = {{"operators", o.operators},
                   {"pipeline registers", pipeline_registers(schedule, a, s.by_line)},
                   {"local memories", local_memories(memories, o.local_ports)},
                   {"load/store units", load_store_units(o, a, s.by_line)},
                   {"channel endpoints", o.channel_ends},
                   {"kernel control", kernel_control(f, a)}};
  return s;
}

}  // namespace threefold::model::detail
