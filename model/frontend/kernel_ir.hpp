#pragma once
// The model's front end: the unmodified .cl file through the portability header's model branch
// to LLVM IR (clang 15, the compiler PoCL itself uses), then what an HLS compiler does before
// scheduling: everything inlined, loops unrolled exactly as their #pragma unroll asks (and no
// other loop), scalars promoted. The same IR serves the estimator and, later, the cycle model.
#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace llvm {
class LLVMContext;
class Module;
}  // namespace llvm

namespace threefold::model {

struct KernelIr {
  std::unique_ptr<llvm::LLVMContext> context;
  std::unique_ptr<llvm::Module> module;
  std::filesystem::path source;
  KernelIr();
  KernelIr(KernelIr&&) noexcept;
  ~KernelIr();
};

// Compiles `source` (a .cl file) with -D defines; throws std::runtime_error with clang's
// messages on failure.
KernelIr compile_kernel_ir(const std::filesystem::path& source,
                           const std::map<std::string, std::string>& defines);

// Runs an LLVM pass pipeline in its textual form ("default<O2>", "mem2reg,instcombine").
void run_pass_pipeline(llvm::Module& module, const std::string& pipeline);

// The HLS-style transformations, in place (exposed for tests that start from their own IR).
void apply_hls_transforms(llvm::Module& module);

}  // namespace threefold::model
