// Widths, memory accesses and object names read off kernel IR (ir_facts.hpp).
#include "estimator/ir_facts.hpp"

#include <fmt/format.h>
#include <llvm/Analysis/ValueTracking.h>
#include <llvm/IR/DerivedTypes.h>
#include <llvm/IR/GlobalVariable.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/Metadata.h>

#include <set>
#include <vector>

#include "estimator/ir_queries.hpp"
#include "frontend/debug_location.hpp"

namespace threefold::model::detail {

int bits_of(llvm::Type* type, const llvm::DataLayout& layout) {
  if (type->isVoidTy() || type->isLabelTy()) return 0;
  if (type->isPointerTy()) return 32;
  return int(layout.getTypeSizeInBits(type).getFixedSize());
}

int lanes_of(llvm::Type* type) {
  if (auto* vector = llvm::dyn_cast<llvm::FixedVectorType>(type))
    return int(vector->getNumElements());
  return 1;
}

int lane_bits_of(llvm::Type* type, const llvm::DataLayout& layout) {
  if (auto* vector = llvm::dyn_cast<llvm::FixedVectorType>(type))
    return bits_of(vector->getElementType(), layout);
  return bits_of(type, layout);
}

bool is_channel_class(const std::string& cls) {
  return cls == "channel_read" || cls == "channel_write";
}

llvm::Type* operation_type(const llvm::Instruction& inst) {
  if (llvm::isa<llvm::CmpInst>(inst)) return inst.getOperand(0)->getType();
  if (auto* store = llvm::dyn_cast<llvm::StoreInst>(&inst))
    return store->getValueOperand()->getType();
  if (op_class(inst) == "channel_write") return inst.getOperand(1)->getType();
  if (op_class(inst) == "channel_read" && inst.getType()->isStructTy())  // non-blocking
    return inst.getType()->getStructElementType(0);
  if (auto* call = llvm::dyn_cast<llvm::CallInst>(&inst);
      call && inst.getType()->isVoidTy() && call->arg_size() > 0)
    return call->getArgOperand(call->arg_size() - 1)->getType();
  return inst.getType();
}

int operation_bits(const llvm::Instruction& inst, const llvm::DataLayout& layout) {
  return bits_of(operation_type(inst), layout);
}

int operation_lanes(const llvm::Instruction& inst) { return lanes_of(operation_type(inst)); }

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
  const unsigned space = pointer->getType()->getPointerAddressSpace();
  // A program-scope array (or a private one) is on chip; so is anything through a __local
  // pointer; a kernel argument, or a global or constant pointer selected from several, is not.
  const bool global_space = space == 1 || space == constant_address_space;
  access.local = space == local_address_space || llvm::isa<llvm::GlobalVariable>(access.object) ||
                 llvm::isa<llvm::AllocaInst>(access.object) ||
                 (!llvm::isa<llvm::Argument>(access.object) && !global_space);
  access.constant = !access.local && space == constant_address_space;
  return access;
}

const llvm::Value* pointer_of(const llvm::Instruction& inst) {
  if (auto* load = llvm::dyn_cast<llvm::LoadInst>(&inst)) return load->getPointerOperand();
  return llvm::cast<llvm::StoreInst>(&inst)->getPointerOperand();
}

std::string line_of(const llvm::Instruction& inst) {
  const std::string location = location_of(inst.getDebugLoc());
  return location == "?" ? "(no line)" : location;
}

// An atomic's pointer operand (a call's first argument), or nullptr for what is no atomic.
const llvm::Value* atomic_pointer(const llvm::Instruction& inst) {
  if (auto* rmw = llvm::dyn_cast<llvm::AtomicRMWInst>(&inst)) return rmw->getPointerOperand();
  if (auto* cmpxchg = llvm::dyn_cast<llvm::AtomicCmpXchgInst>(&inst))
    return cmpxchg->getPointerOperand();
  if (auto* call = llvm::dyn_cast<llvm::CallInst>(&inst); call && call->arg_size() > 0)
    return call->getArgOperand(0);
  return nullptr;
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

bool computed_from(const llvm::Value* value,
                   const std::function<bool(const llvm::Instruction&)>& is_source,
                   bool when_too_far) {
  std::vector<const llvm::Value*> pending{value};
  std::set<const llvm::Value*> seen;
  while (!pending.empty()) {
    const llvm::Value* v = pending.back();
    pending.pop_back();
    if (!seen.insert(v).second) continue;
    if (seen.size() > 4096) return when_too_far;
    const auto* inst = llvm::dyn_cast<llvm::Instruction>(v);
    if (!inst) continue;
    if (is_source(*inst)) return true;
    for (const llvm::Use& use : inst->operands()) pending.push_back(use.get());
  }
  return false;
}

}  // namespace threefold::model::detail
