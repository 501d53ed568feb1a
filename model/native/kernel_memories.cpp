#include "native/kernel_memories.hpp"

#include <llvm/IR/Constants.h>
#include <llvm/IR/GlobalVariable.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/IntrinsicInst.h>
#include <llvm/IR/Metadata.h>
#include <llvm/IR/Module.h>

#include "frontend/sdk_program.hpp"
#include "native/launch_entry.hpp"

namespace threefold::model {
namespace {

constexpr const char* mark = "threefold.kernel_memory";

}  // namespace

void mark_kernel_memories(llvm::Module& module, const SdkProgram& program) {
  for (llvm::Function& f : module) {
    if (!is_kernel(f) || f.empty()) continue;
    const KernelInfo* kernel = program.kernel(f.getName().str());
    if (!kernel || !kernel->single_work_item() || kernel->total_compute_units() > 1) continue;
    for (llvm::Instruction& i : f.getEntryBlock()) {
      auto* alloca = llvm::dyn_cast<llvm::AllocaInst>(&i);
      if (!alloca || !alloca->getAllocatedType()->isArrayTy() || !alloca->isStaticAlloca())
        continue;
      alloca->setMetadata(mark, llvm::MDNode::get(module.getContext(), {}));
    }
  }
}

std::vector<KernelMemory> make_kernel_memories_persistent(llvm::Module& module) {
  std::vector<KernelMemory> memories;
  const llvm::DataLayout& layout = module.getDataLayout();
  for (llvm::Function& f : module) {
    if (f.empty()) continue;
    std::vector<llvm::AllocaInst*> marked;
    for (llvm::Instruction& i : f.getEntryBlock())
      if (auto* alloca = llvm::dyn_cast<llvm::AllocaInst>(&i); alloca && alloca->getMetadata(mark))
        marked.push_back(alloca);
    for (llvm::AllocaInst* alloca : marked) {
      // Lifetime markers would tell the optimiser the contents die with the invocation.
      std::vector<llvm::Instruction*> lifetimes;
      for (llvm::User* user : alloca->users())
        if (auto* call = llvm::dyn_cast<llvm::IntrinsicInst>(user);
            call && call->isLifetimeStartOrEnd())
          lifetimes.push_back(call);
      for (llvm::Instruction* call : lifetimes) call->eraseFromParent();
      llvm::Type* type = alloca->getAllocatedType();
      const std::string symbol = "tf_kernel_memory." + f.getName().str() + "." +
                                 (alloca->hasName() ? alloca->getName().str() : "array") + "." +
                                 std::to_string(memories.size());
      auto* storage = new llvm::GlobalVariable(
          module, type, false, llvm::GlobalValue::ExternalLinkage,
          llvm::Constant::getNullValue(type), symbol, nullptr, llvm::GlobalValue::NotThreadLocal,
          alloca->getType()->getAddressSpace());
      storage->setAlignment(alloca->getAlign());
      storage->setVisibility(llvm::GlobalValue::DefaultVisibility);
      alloca->replaceAllUsesWith(storage);
      alloca->eraseFromParent();
      memories.push_back({symbol, layout.getTypeAllocSize(type).getFixedSize()});
    }
  }
  return memories;
}

}  // namespace threefold::model
