#include "frontend/sdk_hls.hpp"

#include <fmt/format.h>
#include <llvm/Analysis/LoopInfo.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/DebugInfoMetadata.h>
#include <llvm/IR/Dominators.h>
#include <llvm/IR/Metadata.h>
#include <llvm/IR/Module.h>

#include <filesystem>
#include <limits>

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

}  // namespace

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
      // recorded on the loop; the estimator does not price them yet.
      add_loop_property(*best->loop, ("threefold." + pragma.name).c_str(), pragma.value);
    }
  }
}

void prepare_for_hls(SdkModule& module) {
  attach_loop_pragmas(*module.module, module.program);
  replicate_compute_units(*module.module, module.program);
  apply_hls_transforms(*module.module);
}

}  // namespace threefold::model
