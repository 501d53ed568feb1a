#include "pocl/sdk_pocl_analysis.hpp"

#include <llvm/IR/DebugInfoMetadata.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/Module.h>

#include <filesystem>

#include "frontend/channel_lowering.hpp"
#include "frontend/sdk_prelude.hpp"

namespace threefold {
namespace {

// The work-item functions as the front end's spir64 IR names them.
constexpr std::pair<const char*, const char*> work_item_functions[] = {
    {"_Z13get_global_idj", "get_global_id"},
    {"_Z12get_local_idj", "get_local_id"},
    {"_Z12get_group_idj", "get_group_id"},
    {"_Z15get_global_sizej", "get_global_size"},
    {"_Z14get_local_sizej", "get_local_size"},
    {"_Z14get_num_groupsj", "get_num_groups"},
    {"_Z17get_global_offsetj", "get_global_offset"},
    {"_Z12get_work_dimv", "get_work_dim"},
    {"_Z20get_global_linear_idv", "get_global_linear_id"},
    {"_Z19get_local_linear_idv", "get_local_linear_id"},
    {"_Z23get_enqueued_local_sizej", "get_enqueued_local_size"},
};

const char* work_item_function(llvm::StringRef name) {
  for (const auto& [mangled, plain] : work_item_functions)
    if (name == mangled) return plain;
  return nullptr;
}

// The functions whose instructions use `value`, through constant expressions too.
void add_using_functions(const llvm::Value& value, std::set<const llvm::Function*>& functions) {
  for (const llvm::User* user : value.users()) {
    if (const auto* inst = llvm::dyn_cast<llvm::Instruction>(user))
      functions.insert(inst->getFunction());
    else if (llvm::isa<llvm::ConstantExpr>(user))
      add_using_functions(*user, functions);
  }
}

// What one function does itself, and whom it calls.
struct FunctionUse {
  PoclKernelUse own;
  std::set<const llvm::Function*> callees;
};

}  // namespace

const PoclChannelSite* PoclProgramFacts::site(unsigned line, const std::string& channel,
                                              bool read) const {
  for (const PoclChannelSite& s : sites)
    if (s.line == line && s.channel == channel && s.read == read) return &s;
  return nullptr;
}

PoclProgramFacts analyse_for_pocl(const model::SdkModule& module) {
  PoclProgramFacts facts;
  std::map<const llvm::Function*, FunctionUse> uses;
  for (const llvm::Function& f : *module.module) {
    if (f.isDeclaration()) continue;
    FunctionUse& use = uses[&f];
    for (const llvm::BasicBlock& block : f)
      for (const llvm::Instruction& inst : block) {
        const auto* call = llvm::dyn_cast<llvm::CallInst>(&inst);
        if (!call) continue;
        const llvm::Function* callee = call->getCalledFunction();
        if (!callee) continue;
        if (const auto op = model::channel_op_of(*call)) {
          use.own.channels = true;
          PoclChannelSite site;
          site.function = f.getName().str();
          site.channel = model::channel_target(*call, module.program).channel;
          site.read = *op == model::ChannelOp::read || *op == model::ChannelOp::read_nb;
          if (const llvm::DebugLoc& loc = call->getDebugLoc()) {
            site.line = loc.getLine();
            site.file = std::filesystem::path(
                            llvm::cast<llvm::DIScope>(loc.getScope())->getFilename().str())
                            .filename()
                            .string();
          }
          facts.sites.push_back(std::move(site));
        } else if (callee->getName() == model::prelude_compute_id) {
          use.own.compute_id = true;
        } else if (const char* name = work_item_function(callee->getName())) {
          use.own.work_item_functions.insert(name);
        } else if (!callee->isDeclaration()) {
          use.callees.insert(callee);
        }
      }
  }
  for (const llvm::GlobalVariable& g : module.module->globals()) {
    if (g.getAddressSpace() != 3) continue;  // __local in the front end's spir64 IR
    std::set<const llvm::Function*> functions;
    add_using_functions(g, functions);
    for (const llvm::Function* f : functions) uses[f].own.local_variables.insert(g.getName().str());
  }
  for (const model::KernelInfo& kernel : module.program.kernels) {
    const llvm::Function* root = module.module->getFunction(kernel.name);
    PoclKernelUse& total = facts.kernels[kernel.name];
    std::set<const llvm::Function*> seen;
    std::vector<const llvm::Function*> pending;
    if (root) pending.push_back(root);
    while (!pending.empty()) {
      const llvm::Function* f = pending.back();
      pending.pop_back();
      if (!seen.insert(f).second) continue;
      const auto it = uses.find(f);
      if (it == uses.end()) continue;
      const FunctionUse& use = it->second;
      total.work_item_functions.insert(use.own.work_item_functions.begin(),
                                       use.own.work_item_functions.end());
      total.compute_id |= use.own.compute_id;
      total.channels |= use.own.channels;
      total.local_variables.insert(use.own.local_variables.begin(), use.own.local_variables.end());
      pending.insert(pending.end(), use.callees.begin(), use.callees.end());
    }
  }
  return facts;
}

}  // namespace threefold
