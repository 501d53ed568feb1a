#include "native/launch_entry.hpp"

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Module.h>

#include <vector>

namespace threefold::model {

bool is_kernel(const llvm::Function& f) {
  return !f.isDeclaration() && f.getCallingConv() == llvm::CallingConv::SPIR_KERNEL;
}

// Works on opaque-pointer modules (the SDK front end's) and typed-pointer ones (the
// portability-header kernels').
void add_launch_entry(llvm::Function& kernel, const std::string& symbol) {
  llvm::Module& module = *kernel.getParent();
  llvm::LLVMContext& context = module.getContext();
  const bool typed = context.supportsTypedPointers();
  llvm::Type* slot_type = typed ? llvm::Type::getInt8PtrTy(context)
                                : static_cast<llvm::Type*>(llvm::PointerType::get(context, 0));
  llvm::Type* args_type = typed ? slot_type->getPointerTo() : slot_type;
  auto* entry = llvm::Function::Create(
      llvm::FunctionType::get(llvm::Type::getVoidTy(context), {args_type}, false),
      llvm::GlobalValue::ExternalLinkage, symbol, module);
  llvm::IRBuilder<> b(llvm::BasicBlock::Create(context, "entry", entry));
  std::vector<llvm::Value*> args;
  for (llvm::Argument& param : kernel.args()) {
    llvm::Value* slot = b.CreateLoad(
        slot_type, b.CreateConstGEP1_64(slot_type, entry->getArg(0), param.getArgNo()));
    if (param.hasByValAttr()) {
      args.push_back(b.CreatePointerBitCastOrAddrSpaceCast(slot, param.getType()));
    } else {
      llvm::Value* typed_slot =
          typed ? b.CreateBitCast(slot, param.getType()->getPointerTo()) : slot;
      args.push_back(b.CreateLoad(param.getType(), typed_slot));
    }
  }
  llvm::CallInst* call = b.CreateCall(kernel.getFunctionType(), &kernel, args);
  call->setCallingConv(kernel.getCallingConv());
  b.CreateRetVoid();
}

void add_launch_entries(llvm::Module& module) {
  std::vector<llvm::Function*> kernels;
  for (llvm::Function& f : module)
    if (is_kernel(f)) kernels.push_back(&f);
  for (llvm::Function* kernel : kernels)
    add_launch_entry(*kernel, "tf_launch." + kernel->getName().str());
}

}  // namespace threefold::model
