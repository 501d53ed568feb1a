#include "native/instrument.hpp"

#include <fmt/format.h>
#include <llvm/Analysis/LoopInfo.h>
#include <llvm/Analysis/ValueTracking.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/Dominators.h>
#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/Module.h>
#include <llvm/Transforms/Utils/BasicBlockUtils.h>

#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "estimator/estimate.hpp"
#include "estimator/ir_queries.hpp"

namespace threefold::model {
namespace {

llvm::GlobalVariable* counter(llvm::Module& module, const char* name) {
  auto* type = llvm::Type::getInt64Ty(module.getContext());
  return new llvm::GlobalVariable(module, type, false, llvm::GlobalValue::ExternalLinkage,
                                  llvm::ConstantInt::get(type, 0), name);
}

void add_to(llvm::GlobalVariable* counter, uint64_t amount, llvm::Instruction* before) {
  if (amount == 0) return;
  llvm::IRBuilder<> b(before);
  auto* type = counter->getValueType();
  b.CreateStore(b.CreateAdd(b.CreateLoad(type, counter), llvm::ConstantInt::get(type, amount)),
                counter);
}

std::string channel_name(const llvm::Value* pointer) {
  const llvm::Value* object = llvm::getUnderlyingObject(pointer, 32);
  return object->hasName() ? object->getName().str() : "?";
}

// A host pipe is a kernel argument; the host is its other end.
bool is_host_pipe(const llvm::Value* pointer) {
  return llvm::isa<llvm::Argument>(llvm::getUnderlyingObject(pointer, 32));
}

}  // namespace

std::string instrument_for_timing(llvm::Module& module, const DesignEstimate& estimate,
                                  const std::set<std::string>& ndrange_functions) {
  llvm::LLVMContext& context = module.getContext();
  llvm::GlobalVariable* cycles = counter(module, cycles_counter_symbol);
  llvm::GlobalVariable* bytes = counter(module, global_bytes_counter_symbol);
  const llvm::DataLayout& layout = module.getDataLayout();
  nlohmann::json table = {{"design", estimate.design}, {"fmax_mhz", estimate.fmax_mhz}};
  table["sites"] = nlohmann::json::array();
  table["loop_sites"] = nlohmann::json::array();
  llvm::FunctionCallee yield = module.getOrInsertFunction(
      yield_fn, llvm::FunctionType::get(llvm::Type::getVoidTy(context),
                                        {llvm::Type::getInt32Ty(context)}, false));
  std::vector<std::pair<llvm::BasicBlock*, int>> guarded_latches;
  table["kernels"] = nlohmann::json::array();

  std::map<std::string, const KernelEstimate*> kernel_estimates;
  for (const KernelEstimate& k : estimate.kernels) kernel_estimates[k.name] = &k;

  for (llvm::Function& f : module) {
    if (f.isDeclaration() || f.getCallingConv() != llvm::CallingConv::SPIR_KERNEL) continue;
    const auto found = kernel_estimates.find(f.getName().str());
    if (found == kernel_estimates.end())
      throw std::logic_error(fmt::format("no estimate for kernel {}", f.getName().str()));
    const KernelEstimate& k = *found->second;
    nlohmann::json kernel_json = {{"name", k.name},
                                  {"straight_line_latency_cycles", k.straight_line_latency_cycles}};

    // Global-memory bytes and channel sites.
    std::vector<llvm::CallInst*> channel_calls;
    for (llvm::BasicBlock& block : f) {
      for (llvm::Instruction& inst : block) {
        const std::string cls = op_class(inst);
        if (cls == "global_load")
          add_to(bytes, layout.getTypeStoreSize(inst.getType()), &inst);
        else if (cls == "global_store")
          add_to(bytes,
                 layout.getTypeStoreSize(
                     llvm::cast<llvm::StoreInst>(inst).getValueOperand()->getType()),
                 &inst);
        else if (cls == "channel_read" || cls == "channel_write")
          channel_calls.push_back(llvm::cast<llvm::CallInst>(&inst));
      }
    }
    for (llvm::CallInst* call : channel_calls) {
      const bool read = op_class(*call) == "channel_read";
      const int site = int(table["sites"].size());
      table["sites"].push_back({{"kernel", k.name},
                                {"channel", channel_name(call->getArgOperand(0))},
                                {"operation", read ? "read" : "write"},
                                {"location", location_of(call->getDebugLoc())},
                                {"host_pipe", is_host_pipe(call->getArgOperand(0))}});
      llvm::FunctionType* old_type = call->getFunctionType();
      std::vector<llvm::Type*> params(old_type->param_begin(), old_type->param_end());
      params.push_back(llvm::Type::getInt32Ty(context));
      llvm::FunctionCallee callee = module.getOrInsertFunction(
          read ? channel_read_at_fn : channel_write_at_fn,
          llvm::FunctionType::get(old_type->getReturnType(), params, false));
      std::vector<llvm::Value*> args(call->arg_begin(), call->arg_end());
      args.push_back(llvm::ConstantInt::get(llvm::Type::getInt32Ty(context), site));
      llvm::IRBuilder<> b(call);
      llvm::CallInst* replacement = b.CreateCall(callee, args);
      replacement->setDebugLoc(call->getDebugLoc());
      call->replaceAllUsesWith(replacement);
      call->eraseFromParent();
    }
    llvm::DominatorTree dominators(f);
    llvm::LoopInfo loops(dominators);
    const auto preorder = loops.getLoopsInPreorder();
    if (preorder.size() != k.loops.size())
      throw std::logic_error(fmt::format("{}: {} loops in the IR, {} in the estimate", k.name,
                                         preorder.size(), k.loops.size()));
    std::vector<std::pair<llvm::Instruction*, uint64_t>> additions;
    std::map<std::pair<llvm::BasicBlock*, llvm::BasicBlock*>, uint64_t> exit_latency;
    for (size_t i = 0; i < preorder.size(); ++i) {
      const LoopEstimate& e = k.loops[i];
      llvm::SmallVector<llvm::BasicBlock*, 4> latches;
      preorder[i]->getLoopLatches(latches);
      const int loop_site = int(table["loop_sites"].size());
      table["loop_sites"].push_back({{"kernel", k.name}, {"location", e.location}});
      for (llvm::BasicBlock* latch : latches) {
        additions.emplace_back(latch->getTerminator(), e.ii);
        guarded_latches.emplace_back(latch, loop_site);
      }
      llvm::SmallVector<llvm::Loop::Edge, 4> exits;
      preorder[i]->getExitEdges(exits);
      for (const auto& [from, to] : exits)
        exit_latency[{const_cast<llvm::BasicBlock*>(from), const_cast<llvm::BasicBlock*>(to)}] +=
            uint64_t(e.latency_cycles);
      kernel_json["loops"].push_back(
          {{"location", e.location}, {"ii", e.ii}, {"latency_cycles", e.latency_cycles}});
    }
    if (!ndrange_functions.count(k.name))
      additions.emplace_back(&*f.getEntryBlock().getFirstInsertionPt(),
                             uint64_t(k.straight_line_latency_cycles));

    for (const auto& [before, amount] : additions) add_to(cycles, amount, before);
    // Latency goes on a block of its own on each exit edge: an exit block may also be reached
    // without running the loop (a `continue` past it).
    for (const auto& [edge, latency] : exit_latency) {
      llvm::BasicBlock* on_edge = llvm::SplitEdge(edge.first, edge.second);
      add_to(cycles, latency, on_edge->getTerminator());
    }
    for (const auto& [latch, loop_site] : guarded_latches) {
      llvm::IRBuilder<> b(latch->getTerminator());
      llvm::Value* over = b.CreateICmpUGT(
          b.CreateLoad(cycles->getValueType(), cycles),
          llvm::ConstantInt::get(cycles->getValueType(), yield_interval_cycles));
      llvm::Instruction* then = llvm::SplitBlockAndInsertIfThen(over, latch->getTerminator(), false);
      llvm::IRBuilder<>(then).CreateCall(
          yield, {llvm::ConstantInt::get(llvm::Type::getInt32Ty(context), uint64_t(loop_site))});
    }
    guarded_latches.clear();
    table["kernels"].push_back(kernel_json);
  }

  const std::string text = table.dump();
  auto* data = llvm::ConstantDataArray::getString(context, text, true);
  new llvm::GlobalVariable(module, data->getType(), true, llvm::GlobalValue::ExternalLinkage, data,
                           timing_table_symbol);
  return text;
}

}  // namespace threefold::model
