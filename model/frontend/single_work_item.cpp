#include "frontend/single_work_item.hpp"

#include <llvm/IR/Instructions.h>
#include <llvm/IR/Module.h>

#include <set>
#include <string_view>
#include <vector>

#include "frontend/sdk_program.hpp"

namespace threefold::model {
namespace {

// The work-item functions and barriers as clang mangles them for spir64.
constexpr std::string_view work_item_functions[] = {"_Z13get_global_idj",
                                                    "_Z12get_local_idj",
                                                    "_Z12get_group_idj",
                                                    "_Z15get_global_sizej",
                                                    "_Z14get_local_sizej",
                                                    "_Z14get_num_groupsj",
                                                    "_Z17get_global_offsetj",
                                                    "_Z12get_work_dimv",
                                                    "_Z7barrierj",
                                                    "_Z18work_group_barrierj",
                                                    "_Z18work_group_barrierj12memory_scope"};

bool is_work_item_function(std::string_view name) {
  for (std::string_view f : work_item_functions)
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
