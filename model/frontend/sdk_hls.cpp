#include "frontend/sdk_hls.hpp"

#include <fmt/format.h>
#include <llvm/Analysis/LoopInfo.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/DebugInfoMetadata.h>
#include <llvm/IR/Dominators.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/Metadata.h>
#include <llvm/IR/Module.h>

#include <filesystem>
#include <limits>
#include <optional>

#include "frontend/channel_lowering.hpp"
#include "frontend/kernel_ir.hpp"

namespace threefold::model {
namespace {

struct LoopStart {
  llvm::Loop* loop;
  llvm::Function* function;
  std::string file;
  unsigned line;
};

std::string base_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

void add_loop_property(llvm::Loop& loop, const char* name, std::optional<int64_t> value) {
  llvm::LLVMContext& context = loop.getHeader()->getContext();
  llvm::SmallVector<llvm::Metadata*, 4> operands{nullptr};
  if (llvm::MDNode* existing = loop.getLoopID())
    for (unsigned i = 1; i < existing->getNumOperands(); ++i)
      operands.push_back(existing->getOperand(i));
  llvm::SmallVector<llvm::Metadata*, 2> property{llvm::MDString::get(context, name)};
  if (value)
    property.push_back(llvm::ConstantAsMetadata::get(
        llvm::ConstantInt::get(llvm::Type::getInt32Ty(context), uint64_t(*value))));
  operands.push_back(llvm::MDNode::get(context, property));
  llvm::MDNode* id = llvm::MDNode::getDistinct(context, operands);
  id->replaceOperandWith(0, id);
  loop.setLoopID(id);
}

llvm::ConstantAsMetadata* integer_metadata(llvm::LLVMContext& context, unsigned bits,
                                           uint64_t value) {
  return llvm::ConstantAsMetadata::get(
      llvm::ConstantInt::get(llvm::Type::getIntNTy(context, bits), value));
}

llvm::MDNode* memory_attributes_node(llvm::LLVMContext& context, const MemoryAttributes& m) {
  llvm::SmallVector<llvm::Metadata*, 4> attributes;
  for (const auto& [name, values] : m.attributes) {
    llvm::SmallVector<llvm::Metadata*, 2> attribute{llvm::MDString::get(context, name)};
    for (const int64_t v : values) attribute.push_back(integer_metadata(context, 64, uint64_t(v)));
    attributes.push_back(llvm::MDNode::get(context, attribute));
  }
  return llvm::MDNode::get(context, attributes);
}

// A function-scope __local array is the global "<function>.<variable>"; a private array, an
// alloca named after its variable (a numeric suffix where clang had to rename it).
void attach_memory_attributes(llvm::Module& module, const MemoryAttributes& m) {
  llvm::LLVMContext& context = module.getContext();
  llvm::MDNode* node = memory_attributes_node(context, m);
  const std::string global_name = m.function.empty() ? m.variable : m.function + "." + m.variable;
  if (llvm::GlobalVariable* global = module.getGlobalVariable(global_name, true)) {
    global->setMetadata(memory_attributes_metadata, node);
    return;
  }
  llvm::Function* f = m.function.empty() ? nullptr : module.getFunction(m.function);
  if (!f || f->isDeclaration()) return;
  std::vector<llvm::AllocaInst*> exact, renamed;
  for (llvm::BasicBlock& block : *f)
    for (llvm::Instruction& inst : block)
      if (auto* alloca = llvm::dyn_cast<llvm::AllocaInst>(&inst)) {
        const llvm::StringRef name = alloca->getName();
        if (name == m.variable)
          exact.push_back(alloca);
        else if (name.startswith(m.variable) &&
                 name.drop_front(m.variable.size()).ltrim("0123456789").empty())
          renamed.push_back(alloca);
      }
  // A numeric suffix only where clang renamed the variable: never onto another one (buf2 is not
  // buf's when buf itself is there).
  for (llvm::AllocaInst* alloca : exact.empty() ? renamed : exact)
    alloca->setMetadata(memory_attributes_metadata, node);
}

}  // namespace

void attach_kernel_attributes(llvm::Module& module, const SdkProgram& program) {
  llvm::LLVMContext& context = module.getContext();
  for (const KernelInfo& k : program.kernels) {
    llvm::Function* f = module.getFunction(k.name);
    if (!f) continue;
    if (!k.single_work_item())
      f->setMetadata(kernel_ndrange_metadata, llvm::MDNode::get(context, {}));
    f->setMetadata(
        kernel_simd_metadata,
        llvm::MDNode::get(context, {integer_metadata(context, 32, uint64_t(k.simd_work_items))}));
    if (k.scheduler_target_fmax_mhz)
      f->setMetadata(
          kernel_target_fmax_metadata,
          llvm::MDNode::get(
              context, {integer_metadata(context, 32, uint64_t(*k.scheduler_target_fmax_mhz))}));
    std::optional<uint64_t> work_items = k.max_work_group_size;
    if (k.reqd_work_group_size) {
      work_items = 1;
      for (const uint64_t n : *k.reqd_work_group_size) *work_items *= n;
    }
    if (work_items)
      f->setMetadata(kernel_work_group_size_metadata,
                     llvm::MDNode::get(context, {integer_metadata(context, 64, *work_items)}));
    llvm::SmallVector<llvm::Metadata*, 8> sizes;
    for (const KernelParam& p : k.params)
      sizes.push_back(integer_metadata(context, 64, p.local_mem_size_bytes));
    f->setMetadata(kernel_local_mem_size_metadata, llvm::MDNode::get(context, sizes));
  }
  for (const MemoryAttributes& m : program.memories) attach_memory_attributes(module, m);
}

void attach_loop_pragmas(llvm::Module& module, const SdkProgram& program) {
  if (program.loop_pragmas.empty()) return;
  // Loop analyses must outlive the loops we touch: keep them per function.
  std::vector<std::unique_ptr<llvm::DominatorTree>> trees;
  std::vector<std::unique_ptr<llvm::LoopInfo>> infos;
  std::vector<LoopStart> starts;
  for (llvm::Function& f : module) {
    if (f.isDeclaration()) continue;
    trees.push_back(std::make_unique<llvm::DominatorTree>(f));
    infos.push_back(std::make_unique<llvm::LoopInfo>(*trees.back()));
    for (llvm::Loop* loop : infos.back()->getLoopsInPreorder()) {
      const llvm::DebugLoc start = loop->getStartLoc();
      if (!start) continue;
      auto* scope = llvm::cast<llvm::DIScope>(start.getScope());
      starts.push_back({loop, &f, base_name(scope->getFilename().str()), start.getLine()});
    }
  }
  for (const LoopPragma& pragma : program.loop_pragmas) {
    const std::string file = base_name(pragma.location.file);
    LoopStart* best = nullptr;
    for (LoopStart& s : starts)
      if (s.file == file && s.line > pragma.location.line && (!best || s.line < best->line))
        best = &s;
    if (!best)
      throw FrontendError(fmt::format("{}:{}:{}: error: '#pragma {}' is not followed by a loop",
                                      pragma.location.file, pragma.location.line,
                                      pragma.location.column, pragma.name));
    if (pragma.name == "ii") {
      if (!pragma.value || *pragma.value < 1)
        throw FrontendError(fmt::format("{}:{}:{}: error: '#pragma ii' needs a positive integer",
                                        pragma.location.file, pragma.location.line,
                                        pragma.location.column));
      add_loop_property(*best->loop, loop_ii_metadata, pragma.value);
    } else if (pragma.name == "disable_loop_pipelining") {
      add_loop_property(*best->loop, loop_no_pipelining_metadata, std::nullopt);
    } else if (pragma.name == "ivdep") {
      add_loop_property(*best->loop, loop_ivdep_metadata, std::nullopt);
    } else {
      // loop_coalesce, max_concurrency, max_interleaving, speculated_iterations, nofusion:
      // recorded on the loop as threefold.NAME, for the estimator's schedule to read.
      add_loop_property(*best->loop, ("threefold." + pragma.name).c_str(), pragma.value);
    }
  }
}

void prepare_for_hls(SdkModule& module) {
  attach_loop_pragmas(*module.module, module.program);
  attach_kernel_attributes(*module.module, module.program);
  replicate_compute_units(*module.module, module.program);
  apply_hls_transforms(*module.module);
}

}  // namespace threefold::model
