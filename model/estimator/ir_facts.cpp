// Widths, memory accesses and object names read off kernel IR (ir_facts.hpp).
#include "estimator/ir_facts.hpp"

#include <fmt/format.h>
#include <llvm/Analysis/ValueTracking.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/Metadata.h>

#include "estimator/ir_queries.hpp"

namespace threefold::model::detail {

int bits_of(llvm::Type* type, const llvm::DataLayout& layout) {
  if (type->isVoidTy() || type->isLabelTy()) return 0;
  if (type->isPointerTy()) return 32;
  return int(layout.getTypeSizeInBits(type).getFixedSize());
}

bool is_channel_class(const std::string& cls) {
  return cls == "channel_read" || cls == "channel_write";
}

int operation_bits(const llvm::Instruction& inst, const llvm::DataLayout& layout) {
  if (llvm::isa<llvm::CmpInst>(inst)) return bits_of(inst.getOperand(0)->getType(), layout);
  if (auto* store = llvm::dyn_cast<llvm::StoreInst>(&inst))
    return bits_of(store->getValueOperand()->getType(), layout);
  if (op_class(inst) == "channel_write") return bits_of(inst.getOperand(1)->getType(), layout);
  if (op_class(inst) == "channel_read" && inst.getType()->isStructTy())  // non-blocking
    return bits_of(inst.getType()->getStructElementType(0), layout);
  return bits_of(inst.getType(), layout);
}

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

}  // namespace threefold::model::detail
