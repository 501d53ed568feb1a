#include "estimator/estimate.hpp"
#include "estimator/ir_queries.hpp"
#include "frontend/channel_lowering.hpp"
#include "frontend/sdk_hls.hpp"

#include <fmt/format.h>
#include <llvm/ADT/Triple.h>
#include <llvm/Analysis/AssumptionCache.h>
#include <llvm/Analysis/LoopInfo.h>
#include <llvm/Analysis/ScalarEvolution.h>
#include <llvm/Analysis/ScalarEvolutionExpressions.h>
#include <llvm/Analysis/TargetLibraryInfo.h>
#include <llvm/Analysis/ValueTracking.h>
#include <llvm/IR/DebugInfoMetadata.h>
#include <llvm/IR/Dominators.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/IntrinsicInst.h>
#include <llvm/IR/Module.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

namespace threefold::model {

namespace {

int bits_of(llvm::Type* type, const llvm::DataLayout& layout) {
  if (type->isVoidTy() || type->isLabelTy()) return 0;
  if (type->isPointerTy()) return 32;  // an address into a memory of at most 2^32 words
  return int(layout.getTypeSizeInBits(type).getFixedSize());
}

const llvm::Function* called(const llvm::Instruction& inst) {
  if (auto* call = llvm::dyn_cast<llvm::CallInst>(&inst)) return call->getCalledFunction();
  return nullptr;
}

// What a load or store touches: an on-chip memory (a program-scope array: the kernel's
// persistent memories), or global memory through a kernel argument.
struct MemoryAccess {
  const llvm::Value* object = nullptr;
  bool local = false;
  bool store = false;
};

std::optional<MemoryAccess> memory_access(const llvm::Instruction& inst) {
  const llvm::Value* pointer = nullptr;
  MemoryAccess access;
  if (auto* load = llvm::dyn_cast<llvm::LoadInst>(&inst)) {
    pointer = load->getPointerOperand();
  } else if (auto* store = llvm::dyn_cast<llvm::StoreInst>(&inst)) {
    pointer = store->getPointerOperand();
    access.store = true;
  } else {
    return std::nullopt;
  }
  access.object = llvm::getUnderlyingObject(pointer, 32);
  access.local = !llvm::isa<llvm::Argument>(access.object);
  return access;
}

// Integer arithmetic whose every use ends in an address (through extensions, adds, ors, shifts
// and multiplies by constants into GEPs). An HLS compiler folds it into the memory ports; its
// cost is counted once per distinct address form (address_arithmetic), not per instruction.
bool is_address_only(const llvm::Instruction& inst) {
  auto address_op = [](const llvm::User* u) {
    auto* i = llvm::dyn_cast<llvm::Instruction>(u);
    if (!i) return false;
    switch (i->getOpcode()) {
      case llvm::Instruction::Add:
      case llvm::Instruction::Sub:
      case llvm::Instruction::Or:
      case llvm::Instruction::Shl:
      case llvm::Instruction::Mul:
      case llvm::Instruction::SExt:
      case llvm::Instruction::ZExt:
        return true;
      default:
        return false;
    }
  };
  if (!address_op(&inst)) return false;
  std::vector<const llvm::Value*> pending{&inst};
  std::set<const llvm::Value*> seen;
  while (!pending.empty()) {
    const llvm::Value* v = pending.back();
    pending.pop_back();
    if (!seen.insert(v).second) continue;
    if (v->use_empty()) return false;
    for (const llvm::User* user : v->users()) {
      if (llvm::isa<llvm::GetElementPtrInst>(user)) continue;
      if (!address_op(user)) return false;
      pending.push_back(user);
    }
  }
  return true;
}

}  // namespace

std::string op_class(const llvm::Instruction& inst) {
  if (auto access = memory_access(inst))
    return std::string(access->local ? "local_" : "global_") + (access->store ? "store" : "load");
  if (const llvm::Function* f = called(inst)) {
    if (f->getName() == channel_read_fn) return "channel_read";
    if (f->getName() == channel_write_fn) return "channel_write";
    if (const auto op = channel_op_of(llvm::cast<llvm::CallInst>(inst)))
      return *op == ChannelOp::read || *op == ChannelOp::read_nb ? "channel_read" : "channel_write";
    return "";
  }
  if (is_address_only(inst)) return "cast";
  switch (inst.getOpcode()) {
    case llvm::Instruction::Add:
    case llvm::Instruction::Sub:
      return "add";
    case llvm::Instruction::ICmp:
      return "compare";
    case llvm::Instruction::FCmp:
      return "compare";
    case llvm::Instruction::And:
    case llvm::Instruction::Or:
    case llvm::Instruction::Xor:
      return "logic";
    case llvm::Instruction::Select:
      return "select";
    case llvm::Instruction::Shl:
    case llvm::Instruction::LShr:
    case llvm::Instruction::AShr:
      return llvm::isa<llvm::Constant>(inst.getOperand(1)) ? "shift_constant" : "shift_variable";
    case llvm::Instruction::Mul:
      // By a constant: shifts and adds (a power of two is wiring).
      if (auto* c = llvm::dyn_cast<llvm::ConstantInt>(inst.getOperand(1)))
        return c->getValue().isPowerOf2() ? "shift_constant" : "add";
      return "multiply";
    case llvm::Instruction::SDiv:
    case llvm::Instruction::UDiv:
    case llvm::Instruction::SRem:
    case llvm::Instruction::URem:
      return "divide";
    case llvm::Instruction::FAdd:
    case llvm::Instruction::FSub:
      return "fadd";
    case llvm::Instruction::FMul:
      return "fmul";
    case llvm::Instruction::FDiv:
      return "fdiv";
    case llvm::Instruction::PHI:
      return "phi";
    case llvm::Instruction::GetElementPtr:
      return "cast";
    case llvm::Instruction::Trunc:
    case llvm::Instruction::ZExt:
    case llvm::Instruction::SExt:
    case llvm::Instruction::BitCast:
    case llvm::Instruction::AddrSpaceCast:
    case llvm::Instruction::PtrToInt:
    case llvm::Instruction::IntToPtr:
    case llvm::Instruction::ExtractElement:
    case llvm::Instruction::InsertElement:
    case llvm::Instruction::ShuffleVector:
    case llvm::Instruction::ExtractValue:
    case llvm::Instruction::InsertValue:
    case llvm::Instruction::Freeze:
      return "cast";
    case llvm::Instruction::SIToFP:
    case llvm::Instruction::UIToFP:
    case llvm::Instruction::FPToSI:
    case llvm::Instruction::FPToUI:
      return "fadd";
    default:
      return "";
  }
}

namespace {

// A loop property the front end attached (sdk_hls.hpp), with its value.
std::optional<int64_t> loop_property(const llvm::Loop* loop, const char* name) {
  const llvm::MDNode* id = loop->getLoopID();
  if (!id) return std::nullopt;
  for (unsigned i = 1; i < id->getNumOperands(); ++i) {
    const auto* node = llvm::dyn_cast<llvm::MDNode>(id->getOperand(i).get());
    if (!node || node->getNumOperands() == 0) continue;
    const auto* text = llvm::dyn_cast<llvm::MDString>(node->getOperand(0).get());
    if (!text || text->getString() != name) continue;
    if (node->getNumOperands() < 2) return 0;
    return llvm::mdconst::extract<llvm::ConstantInt>(node->getOperand(1))->getSExtValue();
  }
  return std::nullopt;
}

}  // namespace

namespace {

int operation_bits(const llvm::Instruction& inst, const llvm::DataLayout& layout) {
  if (llvm::isa<llvm::CmpInst>(inst)) return bits_of(inst.getOperand(0)->getType(), layout);
  if (auto* store = llvm::dyn_cast<llvm::StoreInst>(&inst))
    return bits_of(store->getValueOperand()->getType(), layout);
  if (op_class(inst) == "channel_write") return bits_of(inst.getOperand(1)->getType(), layout);
  if (op_class(inst) == "channel_read" && inst.getType()->isStructTy())  // non-blocking
    return bits_of(inst.getType()->getStructElementType(0), layout);
  return bits_of(inst.getType(), layout);
}

struct Analysis {
  const CostModel& costs;
  const Device& device;
  const llvm::DataLayout& layout;

  int latency(const llvm::Instruction& inst) const {
    const std::string cls = op_class(inst);
    return cls.empty() ? 0 : costs.op(cls).latency_cycles;
  }

  Resources operator_cost(const llvm::Instruction& inst) const {
    Resources r;
    const std::string cls = op_class(inst);
    if (cls.empty()) return r;
    const OperationCost& c = costs.op(cls);
    const int bits = operation_bits(inst, layout);
    r.alms = c.fixed_alms + c.alms_per_bit * bits;
    if (c.alms_per_bit_per_stage > 0)
      r.alms += c.alms_per_bit_per_stage * bits * std::ceil(std::log2(std::max(2, bits)));
    r.registers = c.fixed_registers;
    r.m20k_blocks = c.fixed_m20k_blocks;
    r.m20k_bits = c.fixed_m20k_blocks * device.m20k_bits_per_block;
    if (c.dsp_per_27x27 > 0) r.dsp_blocks = c.dsp_per_27x27 * std::ceil(bits / 27.0);
    return r;
  }

  // Fewest M20K blocks for depth x width over the device's shapes.
  double m20k_blocks_for(uint64_t depth, int width) const {
    double best = 1e18;
    for (const auto& [d, w] : device.m20k_shapes)
      best = std::min(best, std::ceil(double(depth) / d) * std::ceil(double(width) / w));
    return best;
  }
};

// One loop level: its own instructions (not in subloops) scheduled as soon as possible.
struct LevelSchedule {
  std::vector<const llvm::Instruction*> order;
  std::map<const llvm::Instruction*, int> start, finish;
  int latency = 0;
};

LevelSchedule schedule_level(const std::vector<const llvm::BasicBlock*>& blocks,
                             const Analysis& a) {
  LevelSchedule s;
  std::set<const llvm::Instruction*> own;
  for (const auto* block : blocks)
    for (const auto& inst : *block) own.insert(&inst);
  for (const auto* block : blocks) {
    for (const auto& inst : *block) {
      int start = 0;
      if (!llvm::isa<llvm::PHINode>(inst)) {
        for (const llvm::Use& use : inst.operands()) {
          auto* def = llvm::dyn_cast<llvm::Instruction>(use.get());
          if (def && own.count(def) && s.finish.count(def)) start = std::max(start, s.finish[def]);
        }
      }
      s.order.push_back(&inst);
      s.start[&inst] = start;
      s.finish[&inst] = start + a.latency(inst);
      s.latency = std::max(s.latency, s.finish[&inst]);
    }
  }
  return s;
}

// Address of an access as an affine recurrence of `loop`: its step, or nullptr.
const llvm::SCEV* affine_step(llvm::ScalarEvolution& se, const llvm::Value* pointer,
                              const llvm::Loop* loop) {
  auto* rec = llvm::dyn_cast<llvm::SCEVAddRecExpr>(se.getSCEV(const_cast<llvm::Value*>(pointer)));
  if (!rec || rec->getLoop() != loop || !rec->isAffine()) return nullptr;
  return rec->getStepRecurrence(se);
}

const llvm::Value* pointer_of(const llvm::Instruction& inst) {
  if (auto* load = llvm::dyn_cast<llvm::LoadInst>(&inst)) return load->getPointerOperand();
  return llvm::cast<llvm::StoreInst>(&inst)->getPointerOperand();
}

std::string object_name(const llvm::Value* object, const llvm::Function& kernel) {
  if (object->hasName()) return object->getName().str();
  if (auto* arg = llvm::dyn_cast<llvm::Argument>(object)) {
    if (auto* names = kernel.getMetadata("kernel_arg_name"))
      if (arg->getArgNo() < names->getNumOperands())
        if (auto* name = llvm::dyn_cast<llvm::MDString>(names->getOperand(arg->getArgNo())))
          return name->getString().str();
    return fmt::format("argument {}", arg->getArgNo());
  }
  return "memory";
}

std::vector<const llvm::BasicBlock*> own_blocks(const llvm::Loop* loop, const llvm::LoopInfo& loops,
                                                const llvm::Function& f) {
  std::vector<const llvm::BasicBlock*> blocks;
  for (const llvm::BasicBlock& block : f)
    if (loops.getLoopFor(&block) == loop) blocks.push_back(&block);
  return blocks;
}

// The longest latency of a path from `phi` around to the value it receives from the latch: the
// loop-carried register dependence the II must cover.
int recurrence_latency(const llvm::PHINode& phi, const llvm::Loop& loop, const LevelSchedule& s,
                       const Analysis& a) {
  llvm::BasicBlock* latch = loop.getLoopLatch();
  if (!latch) return 0;
  auto* next = llvm::dyn_cast<llvm::Instruction>(phi.getIncomingValueForBlock(latch));
  if (!next || !s.start.count(next)) return 0;
  std::map<const llvm::Instruction*, int> distance{{&phi, 0}};
  for (const llvm::Instruction* inst : s.order) {
    if (inst == &phi || llvm::isa<llvm::PHINode>(inst)) continue;
    int best = -1;
    for (const llvm::Use& use : inst->operands())
      if (auto* def = llvm::dyn_cast<llvm::Instruction>(use.get()); def && distance.count(def))
        best = std::max(best, distance[def]);
    if (best >= 0) distance[inst] = best + a.latency(*inst);
  }
  return distance.count(next) ? distance[next] : 0;
}

void analyse_loops(llvm::Function& f, llvm::LoopInfo& loops, llvm::DominatorTree& dominators,
                   llvm::ScalarEvolution& se, const Analysis& a, KernelEstimate& k,
                   std::map<const llvm::Loop*, size_t>& index_of, Resources& pipeline_registers) {
  auto add_pipeline_registers = [&](const LevelSchedule& s) {
    for (const llvm::Instruction* inst : s.order) {
      const int bits = bits_of(inst->getType(), a.layout);
      if (bits == 0) continue;
      int last_use = s.finish.at(inst);
      for (const llvm::User* user : inst->users())
        if (auto* u = llvm::dyn_cast<llvm::Instruction>(user); u && s.start.count(u))
          last_use = std::max(last_use, s.start.at(u));
      // An M20K read is registered inside the block; other multi-cycle results need a register.
      const bool registered_in_block = op_class(*inst) == "local_load";
      const int stages =
          (a.latency(*inst) > 0 && !registered_in_block ? 1 : 0) + (last_use - s.finish.at(inst));
      pipeline_registers.registers += double(bits) * stages;
    }
  };
  // The straight-line code outside every loop.
  const LevelSchedule straight_line = schedule_level(own_blocks(nullptr, loops, f), a);
  add_pipeline_registers(straight_line);
  k.straight_line_latency_cycles = std::max(1, straight_line.latency);

  for (llvm::Loop* loop : loops.getLoopsInPreorder()) {
    const LevelSchedule s = schedule_level(own_blocks(loop, loops, f), a);
    add_pipeline_registers(s);
    LoopEstimate e;
    e.kernel = f.getName().str();
    e.depth = int(loop->getLoopDepth());
    e.location = location_of(loop->getStartLoc());
    if (const unsigned trip = se.getSmallConstantTripCount(loop); trip > 0) e.trip_count = trip;
    e.latency_cycles = std::max(1, s.latency);
    if (const llvm::Loop* parent = loop->getParentLoop(); parent && parent->getLoopLatch())
      e.conditional = !dominators.dominates(loop->getHeader(), parent->getLoopLatch());

    int ii = 1;
    std::string reason = "no loop-carried dependence longer than a cycle";
    for (const llvm::PHINode& phi : loop->getHeader()->phis()) {
      const int rec = recurrence_latency(phi, *loop, s, a);
      if (rec > ii) {
        ii = rec;
        reason = fmt::format("loop-carried dependence through a register ({}-bit value, {} cycles)",
                             bits_of(phi.getType(), a.layout), rec);
      }
    }
    // Loop-carried dependences through memory: a load and a store of the same memory whose
    // addresses are not the same affine walk may touch one word in consecutive iterations.
    std::map<const llvm::Value*, std::vector<const llvm::Instruction*>> accesses;
    bool channel = false;
    for (const llvm::Instruction* inst : s.order) {
      if (auto access = memory_access(*inst)) accesses[access->object].push_back(inst);
      const std::string cls = op_class(*inst);
      channel |= cls == "channel_read" || cls == "channel_write";
    }
    for (const auto& [object, list] : accesses) {
      const llvm::SCEV* first_step = nullptr;
      bool independent = true, has_load = false, has_store = false;
      for (const llvm::Instruction* inst : list) {
        has_load |= llvm::isa<llvm::LoadInst>(inst);
        has_store |= llvm::isa<llvm::StoreInst>(inst);
        const llvm::SCEV* step = affine_step(se, pointer_of(*inst), loop);
        if (!step || (first_step && step != first_step)) independent = false;
        if (step && !first_step) first_step = step;
      }
      if (!has_load || !has_store || independent) continue;
      for (const llvm::Instruction* load : list) {
        if (!llvm::isa<llvm::LoadInst>(load)) continue;
        for (const llvm::Instruction* store : list) {
          if (!llvm::isa<llvm::StoreInst>(store)) continue;
          const int rec = std::max(0, s.finish.at(store) - s.start.at(load));
          if (rec > ii) {
            ii = rec;
            reason = fmt::format(
                "loop-carried dependence through memory {} (load {} -> store {}, {} cycles)",
                object_name(object, f), location_of(load->getDebugLoc()),
                location_of(store->getDebugLoc()), rec);
          }
        }
      }
    }
    if (const auto asked = loop_property(loop, loop_ii_metadata); asked && *asked > ii) {
      ii = int(*asked);
      reason = fmt::format("#pragma ii {}", ii);
    }
    if (channel && ii == 1) reason += "; channel operations may stall it";
    if (!loop->getSubLoops().empty()) reason += "; inner loops run serially inside each iteration";
    e.ii = ii;
    e.ii_reason = reason;
    index_of[loop] = k.loops.size();
    if (const llvm::Loop* parent = loop->getParentLoop())
      k.loops[index_of[parent]].subloops.push_back(k.loops.size());
    k.loops.push_back(e);
  }
  // Cycles per invocation, innermost first: trip * (II + unconditional subloops) + latency.
  for (size_t i = k.loops.size(); i-- > 0;) {
    LoopEstimate& e = k.loops[i];
    double per_iteration = e.ii;
    bool known = true;
    for (size_t sub : e.subloops) {
      if (k.loops[sub].conditional) continue;
      if (!k.loops[sub].cycles_per_invocation)
        known = false;
      else
        per_iteration += *k.loops[sub].cycles_per_invocation;
    }
    if (known && e.trip_count)
      e.cycles_per_invocation = double(*e.trip_count) * per_iteration + e.latency_cycles;
  }
}

// An address as a linear form: terms (value -> coefficient) plus a constant. Two accesses whose
// terms agree differ by a constant: an unrolled loop's walk over consecutive words.
struct LinearAddress {
  std::map<const llvm::Value*, int64_t> terms;
  int64_t constant = 0;
};

void accumulate_linear(const llvm::Value* v, int64_t scale, LinearAddress& out, int depth = 0) {
  if (auto* c = llvm::dyn_cast<llvm::ConstantInt>(v)) {
    out.constant += scale * c->getSExtValue();
    return;
  }
  if (depth < 16) {
    if (auto* cast = llvm::dyn_cast<llvm::CastInst>(v);
        cast && (llvm::isa<llvm::SExtInst>(cast) || llvm::isa<llvm::ZExtInst>(cast)))
      return accumulate_linear(cast->getOperand(0), scale, out, depth + 1);
    if (auto* bin = llvm::dyn_cast<llvm::BinaryOperator>(v)) {
      auto* rhs_constant = llvm::dyn_cast<llvm::ConstantInt>(bin->getOperand(1));
      switch (bin->getOpcode()) {
        case llvm::Instruction::Add:
        // instcombine writes base + k as `or` when it knows the bits are disjoint.
        case llvm::Instruction::Or:
          if (bin->getOpcode() == llvm::Instruction::Or && !rhs_constant) break;
          accumulate_linear(bin->getOperand(0), scale, out, depth + 1);
          accumulate_linear(bin->getOperand(1), scale, out, depth + 1);
          return;
        case llvm::Instruction::Sub:
          accumulate_linear(bin->getOperand(0), scale, out, depth + 1);
          accumulate_linear(bin->getOperand(1), -scale, out, depth + 1);
          return;
        case llvm::Instruction::Mul:
          if (rhs_constant)
            return accumulate_linear(bin->getOperand(0), scale * rhs_constant->getSExtValue(), out,
                                     depth + 1);
          break;
        case llvm::Instruction::Shl:
          if (rhs_constant)
            return accumulate_linear(bin->getOperand(0), scale << rhs_constant->getZExtValue(), out,
                                     depth + 1);
          break;
        default:
          break;
      }
    }
  }
  if ((out.terms[v] += scale) == 0) out.terms.erase(v);
}

LinearAddress address_of(const llvm::Instruction& access) {
  LinearAddress a;
  auto* gep = llvm::dyn_cast<llvm::GetElementPtrInst>(pointer_of(access));
  if (!gep || gep->getNumIndices() == 0) {
    a.terms[pointer_of(access)] = 1;
    return a;
  }
  accumulate_linear(gep->getOperand(gep->getNumOperands() - 1), 1, a);
  return a;
}

// Banking and ports. In one loop level, accesses whose addresses differ by constants (an
// unrolled walk over consecutive words) are a group; the largest group sets the number of banks,
// one access of a group per bank. Loop levels of a single-work-item kernel run one after the
// other, so each bank needs the ports of its busiest level, not the sum.
void estimate_memories(llvm::Function& f, llvm::LoopInfo& loops, const Analysis& a,
                       KernelEstimate& k) {
  std::map<const llvm::GlobalVariable*, std::vector<const llvm::Instruction*>> sites;
  for (const llvm::BasicBlock& block : f)
    for (const llvm::Instruction& inst : block)
      if (auto access = memory_access(inst); access && access->local)
        if (auto* global = llvm::dyn_cast<llvm::GlobalVariable>(access->object))
          sites[global].push_back(&inst);

  for (const auto& [global, list] : sites) {
    MemoryEstimate m;
    m.name = global->getName().str();
    llvm::Type* type = global->getValueType();
    uint64_t words = 1;
    while (auto* array = llvm::dyn_cast<llvm::ArrayType>(type)) {
      words *= array->getNumElements();
      type = array->getElementType();
    }
    m.words = words;
    m.width_bits = bits_of(type, a.layout);
    struct Group {
      bool load;
      std::set<int64_t> offsets;
    };
    using Key = std::pair<std::map<const llvm::Value*, int64_t>, bool>;
    std::map<const llvm::Loop*, std::map<Key, Group>> levels;
    for (const llvm::Instruction* inst : list) {
      const LinearAddress address = address_of(*inst);
      const bool load = llvm::isa<llvm::LoadInst>(inst);
      Group& g = levels[loops.getLoopFor(inst->getParent())][{address.terms, load}];
      g.load = load;
      g.offsets.insert(address.constant);
    }
    size_t banks = 1;
    for (const auto& [level, groups] : levels)
      for (const auto& [key, g] : groups) banks = std::max(banks, g.offsets.size());
    m.banks = int(banks);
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
    // A replicate has one read and one write port; double pumped, four ports, at most three reads.
    m.single_pumped_replicates = m.reads_per_bank;
    const int double_read_ports = std::max(1, std::min(3, 4 - m.writes_per_bank));
    m.double_pumped_replicates = (m.reads_per_bank + double_read_ports - 1) / double_read_ports;
    const uint64_t depth = (m.words + uint64_t(m.banks) - 1) / uint64_t(m.banks);
    const double blocks_per_replicate = a.m20k_blocks_for(depth, m.width_bits) * m.banks;
    const bool single_possible = m.writes_per_bank <= 1;
    m.double_pumped = !single_possible || m.double_pumped_replicates < m.single_pumped_replicates;
    m.replicates = m.double_pumped ? m.double_pumped_replicates : m.single_pumped_replicates;
    m.resources.m20k_blocks = blocks_per_replicate * m.replicates;
    m.resources.m20k_bits = double(m.words) * m.width_bits * m.replicates;
    const int ports = m.reads_per_bank + m.writes_per_bank;
    m.resources.alms = a.costs.memory_alms_per_bank_port * m.banks * m.replicates * ports;
    m.resources.registers = a.costs.memory_registers_per_bank_port * m.banks * m.replicates * ports;
    k.memories.push_back(m);
  }
}

}  // namespace

DesignEstimate estimate_module(const std::string& design, llvm::Module& module,
                               const CostModel& costs, const Device& device) {
  DesignEstimate d;
  d.design = design;
  d.device = device;
  const Analysis a{costs, device, module.getDataLayout()};
  llvm::TargetLibraryInfoImpl library_info(llvm::Triple(module.getTargetTriple()));
  std::map<std::string, ChannelEstimate> channels;

  for (llvm::Function& f : module) {
    if (f.isDeclaration() || f.getCallingConv() != llvm::CallingConv::SPIR_KERNEL) continue;
    KernelEstimate k;
    k.name = f.getName().str();
    llvm::DominatorTree dominators(f);
    llvm::LoopInfo loops(dominators);
    llvm::TargetLibraryInfo libraries(library_info);
    llvm::AssumptionCache assumptions(f);
    llvm::ScalarEvolution se(f, libraries, assumptions, dominators, loops);
    std::map<const llvm::Loop*, size_t> index_of;
    Resources pipeline;
    analyse_loops(f, loops, dominators, se, a, k, index_of, pipeline);
    estimate_memories(f, loops, a, k);

    Resources operators, load_store_units, local_ports, channel_ends, control;
    std::set<std::tuple<const llvm::Loop*, const llvm::Value*, std::string,
                        std::map<const llvm::Value*, int64_t>>>
        lsu_groups;
    double worst_stage_ns = 0;
    std::string worst;
    for (const llvm::BasicBlock& block : f) {
      for (const llvm::Instruction& inst : block) {
        const std::string cls = op_class(inst);
        if (cls.empty()) continue;
        const Resources r = a.operator_cost(inst);
        if (cls == "global_load" || cls == "global_store") {
          // Accesses of one iteration to adjacent words of one buffer share one wide LSU.
          const LinearAddress address = address_of(inst);
          lsu_groups.insert({loops.getLoopFor(inst.getParent()), memory_access(inst)->object, cls,
                             address.terms});
        } else if (cls == "local_load" || cls == "local_store")
          local_ports += r;
        else if (cls == "channel_read" || cls == "channel_write")
          channel_ends += r;
        else
          operators += r;
        if (cls == "channel_read" || cls == "channel_write") {
          const llvm::Value* object = llvm::getUnderlyingObject(inst.getOperand(0), 32);
          const std::string name = object_name(object, f);
          ChannelEstimate& c = channels[name];
          c.name = name;
          auto* global = llvm::dyn_cast<llvm::GlobalVariable>(object);
          if (global && global->getMetadata(channel_metadata))
            c.depth = int(llvm::mdconst::extract<llvm::ConstantInt>(
                              global->getMetadata(channel_metadata)->getOperand(0))
                              ->getSExtValue());
          else if (global && global->hasInitializer())
            if (auto* init = llvm::dyn_cast<llvm::ConstantStruct>(global->getInitializer()))
              c.depth = int(llvm::cast<llvm::ConstantInt>(init->getOperand(0))->getSExtValue());
          c.width_bits = operation_bits(inst, a.layout);
          auto& side = cls == "channel_write" ? c.writers : c.readers;
          if (std::find(side.begin(), side.end(), k.name) == side.end()) side.push_back(k.name);
          if (llvm::isa<llvm::Argument>(object)) {
            c.host_pipe = true;
            auto& host_side = cls == "channel_write" ? c.readers : c.writers;
            if (host_side.empty()) host_side.push_back("host");
          }
        }
        // fmax: an operation's delay plus the routing its fanout needs, within one stage.
        const size_t fanout =
            std::max<size_t>(1, std::distance(inst.user_begin(), inst.user_end()));
        const double stage_ns = costs.op(cls).delay_ns +
                                costs.routing_ns_per_fanout_doubling * std::log2(double(fanout)) +
                                costs.register_setup_ns;
        if (stage_ns > worst_stage_ns) {
          worst_stage_ns = stage_ns;
          worst = fmt::format("{} at {} ({} bits, fanout {})", cls, location_of(inst.getDebugLoc()),
                              operation_bits(inst, a.layout), fanout);
        }
      }
    }
    // Address arithmetic: per distinct linear form of a loop level, one adder per extra term and
    // per constant multiplier that is not a power of two.
    Resources addresses;
    std::set<std::pair<const llvm::Loop*, std::map<const llvm::Value*, int64_t>>> forms;
    for (const llvm::BasicBlock& block : f)
      for (const llvm::Instruction& inst : block)
        if (memory_access(inst)) forms.insert({loops.getLoopFor(&block), address_of(inst).terms});
    for (const auto& [level, terms] : forms) {
      double adders = terms.empty() ? 0 : double(terms.size()) - 1;
      for (const auto& [term, coefficient] : terms)
        if (coefficient != 1 && (coefficient & (coefficient - 1)) != 0) adders += 1;
      addresses.alms += adders * 32 * costs.op("add").alms_per_bit;
    }
    operators += addresses;
    for (const auto& group : lsu_groups) {
      const OperationCost& c = costs.op(std::get<2>(group));
      load_store_units += Resources{c.fixed_alms, c.fixed_registers, c.fixed_m20k_blocks,
                                    c.fixed_m20k_blocks * device.m20k_bits_per_block, 0};
    }
    control.alms = costs.kernel_control_alms;
    control.registers = costs.kernel_control_registers;
    for (const llvm::Argument& arg : f.args()) {
      control.alms += costs.argument_alms_per_bit * bits_of(arg.getType(), a.layout);
      control.registers += costs.argument_registers_per_bit * bits_of(arg.getType(), a.layout);
    }
    Resources memories;
    for (const MemoryEstimate& m : k.memories) memories += m.resources;
    memories += local_ports;
    k.by_source = {{"operators", operators},
                   {"pipeline registers", pipeline},
                   {"local memories", memories},
                   {"load/store units", load_store_units},
                   {"channel endpoints", channel_ends},
                   {"kernel control", control}};
    for (const auto& [source, r] : k.by_source) k.total += r;
    const double stage_fmax =
        worst_stage_ns > 0 ? 1000.0 / worst_stage_ns : device.kernel_clock_limit_mhz;
    if (stage_fmax < device.kernel_clock_limit_mhz) {
      k.fmax_mhz = stage_fmax;
      k.fmax_reason = "slowest stage: " + worst;
    } else {
      k.fmax_mhz = device.kernel_clock_limit_mhz;
      k.fmax_reason = "the board's kernel clock limit";
    }
    // The loop that limits the kernel: the outermost data-dependent loop (the event loop).
    for (size_t i = 0; i < k.loops.size(); ++i) {
      if (k.loops[i].depth != 1 || k.loops[i].trip_count) continue;
      k.critical_loop = i;
      double cycles = k.loops[i].ii;
      std::vector<std::string> extra;
      for (size_t sub : k.loops[i].subloops) {
        const LoopEstimate& s = k.loops[sub];
        if (s.cycles_per_invocation && !s.conditional)
          cycles += *s.cycles_per_invocation;
        else if (s.cycles_per_invocation)
          extra.push_back(
              fmt::format("+{:.0f} when {} runs", *s.cycles_per_invocation, s.location));
        for (size_t inner : s.subloops)
          if (k.loops[inner].conditional && k.loops[inner].cycles_per_invocation)
            extra.push_back(fmt::format("+{:.0f} per iteration of {} that runs {}",
                                        *k.loops[inner].cycles_per_invocation, s.location,
                                        k.loops[inner].location));
      }
      k.cycles_per_event = cycles;
      k.cycles_per_event_note = extra.empty() ? "" : fmt::format("{}", fmt::join(extra, "; "));
      break;
    }
    d.kernels.push_back(std::move(k));
  }
  for (auto& [name, c] : channels) {
    const double bits = double(c.width_bits) * c.depth;
    if (c.host_pipe) {
      c.implementation = "host pipe";
    } else if (bits <= device.register_fifo_max_bits) {
      c.implementation = "registers";
      c.resources.registers = bits;
    } else {
      c.implementation = "M20K";
      c.resources.m20k_blocks = a.m20k_blocks_for(uint64_t(c.depth), c.width_bits);
      c.resources.m20k_bits = bits;
    }
    c.resources.alms += costs.fifo_control_alms;
    c.resources.registers += costs.fifo_control_registers;
    d.channels.push_back(c);
  }
  for (const auto& k : d.kernels) d.kernels_total += k.total;
  for (const auto& c : d.channels) d.kernels_total += c.resources;
  d.board_support_package = device.board_support_package;
  d.total = d.kernels_total;
  d.total += d.board_support_package;
  d.fmax_mhz = device.kernel_clock_limit_mhz;
  d.fmax_reason = "the board's kernel clock limit";
  for (const auto& k : d.kernels)
    if (k.fmax_mhz < d.fmax_mhz) {
      d.fmax_mhz = k.fmax_mhz;
      d.fmax_reason = k.name + ": " + k.fmax_reason;
    }
  return d;
}

}  // namespace threefold::model
