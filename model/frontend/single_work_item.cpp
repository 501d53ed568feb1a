#include "frontend/single_work_item.hpp"

#include <llvm/IR/Instructions.h>
#include <llvm/IR/Module.h>

#include <set>
#include <string_view>
#include <vector>

#include "frontend/sdk_program.hpp"

namespace threefold::model {
namespace {

bool is_work_item_function(std::string_view name) {
  for (const WorkItemFunction& f : work_item_functions)
    if (name == f.name) return true;
  for (const char* f : barrier_functions)
    if (name == f) return true;
  return false;
}

bool calls_work_item_functions(const llvm::Function& kernel) {
  std::set<const llvm::Function*> seen{&kernel};
  std::vector<const llvm::Function*> todo{&kernel};
  while (!todo.empty()) {
    const llvm::Function* f = todo.back();
    todo.pop_back();
    for (const llvm::BasicBlock& block : *f)
      for (const llvm::Instruction& i : block) {
        const auto* call = llvm::dyn_cast<llvm::CallBase>(&i);
        const llvm::Function* callee = call ? call->getCalledFunction() : nullptr;
        if (!callee) continue;
        if (is_work_item_function(callee->getName())) return true;
        if (!callee->isDeclaration() && seen.insert(callee).second) todo.push_back(callee);
      }
  }
  return false;
}

}  // namespace

void infer_single_work_items(const llvm::Module& module, SdkProgram& program) {
  for (KernelInfo& k : program.kernels)
    if (const llvm::Function* f = module.getFunction(k.name))
      k.uses_work_item_functions = calls_work_item_functions(*f);
}

}  // namespace threefold::model
