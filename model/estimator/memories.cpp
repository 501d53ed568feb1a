// Local memories (memories.hpp), from the kernel's loads and stores of program-scope arrays and of
// private arrays too large for registers (the SDK keeps a dynamically indexed private array in
// registers only up to 64 bytes in a single-work-item kernel, model/data/*_costs.json), the
// device's M20K shapes (model/data/device_*.json) and the cost model's port logic per bank and
// port (model/data/*_costs.json).
//
// Banking and ports. In one loop level, accesses whose addresses differ by constants (an unrolled
// walk over consecutive words) are a group; the largest group sets the number of banks, one access
// of a group per bank. Loop levels of a single-work-item kernel run one after the other, so each
// bank needs the ports of its busiest level, not the sum.
#include "estimator/memories.hpp"

#include <llvm/Analysis/LoopInfo.h>
#include <llvm/IR/DerivedTypes.h>
#include <llvm/IR/GlobalVariable.h>
#include <llvm/IR/Instructions.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "estimator/addresses.hpp"
#include "estimator/ir_facts.hpp"

namespace threefold::model::detail {

double m20k_blocks_for(uint64_t depth, int width, const Device& device) {
  double best = 1e18;
  for (const auto& [d, w] : device.m20k_shapes)
    best = std::min(best, std::ceil(double(depth) / d) * std::ceil(double(width) / w));
  return best;
}

namespace {

// Each memory's accesses, memories in the order of their first access (a stable order for reports).
using Sites = std::vector<std::pair<const llvm::Value*, std::vector<const llvm::Instruction*>>>;

// Accesses of one loop level that differ by constant offsets, loads apart from stores.
struct Group {
  bool load;
  std::set<int64_t> offsets;
};
using GroupKey = std::pair<std::map<const llvm::Value*, int64_t>, bool>;
using Levels = std::map<const llvm::Loop*, std::map<GroupKey, Group>>;

// The array type of an on-chip memory: a program-scope array, or a private array (an alloca the
// HLS transforms left: one they could not promote to registers) above the register limit.
llvm::Type* memory_type(const llvm::Value& object, const Analysis& a) {
  if (auto* global = llvm::dyn_cast<llvm::GlobalVariable>(&object)) return global->getValueType();
  if (auto* alloca = llvm::dyn_cast<llvm::AllocaInst>(&object)) {
    llvm::Type* type = alloca->getAllocatedType();
    if (!type->isArrayTy()) return nullptr;
    const uint64_t bytes = a.layout.getTypeAllocSize(type).getFixedValue();
    return double(bytes) > a.costs.private_array_register_limit_bytes ? type : nullptr;
  }
  return nullptr;
}

}  // namespace

bool private_array_in_registers(const llvm::Value& object, const Analysis& a) {
  auto* alloca = llvm::dyn_cast<llvm::AllocaInst>(&object);
  return alloca && double(a.layout.getTypeAllocSize(alloca->getAllocatedType()).getFixedValue()) <=
                       a.costs.private_array_register_limit_bytes;
}

namespace {

Sites access_sites(const llvm::Function& f, const Analysis& a) {
  Sites sites;
  std::map<const llvm::Value*, size_t> index;
  for (const llvm::BasicBlock& block : f)
    for (const llvm::Instruction& inst : block)
      if (auto access = memory_access(inst); access && access->local)
        if (memory_type(*access->object, a)) {
          auto [it, added] = index.try_emplace(access->object, sites.size());
          if (added) sites.push_back({access->object, {}});
          sites[it->second].second.push_back(&inst);
        }
  return sites;
}

// Words (over every array dimension) and the width of one element.
void set_shape(const llvm::Value& object, const Analysis& a, MemoryEstimate& m) {
  llvm::Type* type = memory_type(object, a);
  uint64_t words = 1;
  while (auto* array = llvm::dyn_cast<llvm::ArrayType>(type)) {
    words *= array->getNumElements();
    type = array->getElementType();
  }
  m.words = words;
  m.width_bits = bits_of(type, a.layout);
}

Levels group_accesses(const std::vector<const llvm::Instruction*>& sites,
                      const llvm::LoopInfo& loops) {
  Levels levels;
  for (const llvm::Instruction* inst : sites) {
    const LinearAddress address = address_of(*inst);
    const bool load = llvm::isa<llvm::LoadInst>(inst);
    Group& g = levels[loops.getLoopFor(inst->getParent())][{address.terms, load}];
    g.load = load;
    g.offsets.insert(address.constant);
  }
  return levels;
}

size_t banks_of(const Levels& levels) {
  size_t banks = 1;
  for (const auto& [level, groups] : levels)
    for (const auto& [key, g] : groups) banks = std::max(banks, g.offsets.size());
  return banks;
}

// Ports per bank of the busiest level, at least one read and one write.
void set_ports(const Levels& levels, size_t banks, MemoryEstimate& m) {
  for (const auto& [level, groups] : levels) {
    int reads = 0, writes = 0;
    for (const auto& [key, g] : groups) {
      // A group as wide as the banking is one port per bank; any other access, one per site.
      const int ports = g.offsets.size() == banks ? 1 : int(g.offsets.size());
      (g.load ? reads : writes) += ports;
    }
    m.reads_per_bank = std::max(m.reads_per_bank, reads);
    m.writes_per_bank = std::max(m.writes_per_bank, writes);
  }
  m.reads_per_bank = std::max(m.reads_per_bank, 1);
  m.writes_per_bank = std::max(m.writes_per_bank, 1);
}

// A replicate has one read and one write port; double pumped, four ports, at most three reads.
// Double pumping when more than one write needs it or it saves replicates.
void set_replicates(MemoryEstimate& m) {
  m.single_pumped_replicates = m.reads_per_bank;
  const int double_read_ports = std::max(1, std::min(3, 4 - m.writes_per_bank));
  m.double_pumped_replicates = (m.reads_per_bank + double_read_ports - 1) / double_read_ports;
  const bool single_possible = m.writes_per_bank <= 1;
  m.double_pumped = !single_possible || m.double_pumped_replicates < m.single_pumped_replicates;
  m.replicates = m.double_pumped ? m.double_pumped_replicates : m.single_pumped_replicates;
}

void set_cost(const Analysis& a, MemoryEstimate& m) {
  const uint64_t depth = (m.words + uint64_t(m.banks) - 1) / uint64_t(m.banks);
  const double blocks_per_replicate = m20k_blocks_for(depth, m.width_bits, a.device) * m.banks;
  m.resources.m20k_blocks = blocks_per_replicate * m.replicates;
  m.resources.m20k_bits = double(m.words) * m.width_bits * m.replicates;
  const int ports = m.reads_per_bank + m.writes_per_bank;
  m.resources.alms = a.costs.memory_alms_per_bank_port * m.banks * m.replicates * ports;
  m.resources.registers = a.costs.memory_registers_per_bank_port * m.banks * m.replicates * ports;
}

MemoryEstimate estimate_memory(const llvm::Value& object,
                               const std::vector<const llvm::Instruction*>& sites,
                               const llvm::LoopInfo& loops, const Analysis& a) {
  MemoryEstimate m;
  m.name = object.getName().str();
  set_shape(object, a, m);
  const Levels levels = group_accesses(sites, loops);
  const size_t banks = banks_of(levels);
  m.banks = int(banks);
  set_ports(levels, banks, m);
  set_replicates(m);
  set_cost(a, m);
  return m;
}

}  // namespace

std::vector<MemoryEstimate> estimate_memories(const llvm::Function& f, const llvm::LoopInfo& loops,
                                              const Analysis& a) {
  std::vector<MemoryEstimate> memories;
  for (const auto& [object, list] : access_sites(f, a))
    memories.push_back(estimate_memory(*object, list, loops, a));
  return memories;
}

}  // namespace threefold::model::detail
