#include "native/native_module.hpp"

#include "native/launch_entry.hpp"

#include <fmt/format.h>
#include <llvm/Bitcode/BitcodeWriter.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/Module.h>
#include <llvm/Support/FileSystem.h>
#include <llvm/Support/raw_ostream.h>

#include <stdexcept>

#include "estimator/cost_model.hpp"
#include "estimator/estimate.hpp"
#include "frontend/kernel_ir.hpp"
#include "native/instrument.hpp"
#include "support/content_hash.hpp"
#include "support/run_process.hpp"
#include "support/source_paths.hpp"
#include "support/text_file.hpp"

namespace threefold::model {
namespace {

constexpr const char* host_triple = "x86_64-pc-linux-gnu";
constexpr const char* host_data_layout =
    "e-m:e-p270:32:32-p271:32:32-p272:64:64-i64:64-f80:128-n8:16:32:64-S128";

}  // namespace

void retarget_to_host(llvm::Module& module) {
  module.setTargetTriple(host_triple);
  module.setDataLayout(host_data_layout);
  for (llvm::Function& function : module) {
    function.setCallingConv(llvm::CallingConv::C);
    function.removeFnAttr(llvm::Attribute::NoUnwind);
    if (!function.isDeclaration()) function.setUWTableKind(llvm::UWTableKind::Async);
    for (llvm::BasicBlock& block : function)
      for (llvm::Instruction& inst : block)
        if (auto* call = llvm::dyn_cast<llvm::CallInst>(&inst))
          call->setCallingConv(llvm::CallingConv::C);
  }
}

void compile_to_shared_object(llvm::Module& module, const std::filesystem::path& stem,
                              const std::vector<std::filesystem::path>& shims) {
  {
    std::error_code error;
    llvm::raw_fd_ostream out(stem.string() + ".bc", error, llvm::sys::fs::OF_None);
    if (error) throw std::runtime_error(fmt::format("{}.bc: {}", stem.string(), error.message()));
    llvm::WriteBitcodeToFile(module, out);
  }
  run_tool("native kernel build",
                    {"llc-15", "-O2", "-relocation-model=pic", "-filetype=obj",
                     stem.string() + ".bc", "-o", stem.string() + ".o"});
  std::vector<std::string> link{"gcc", "-O2", "-fPIC", "-fexceptions", "-shared", "-Wl,-Bsymbolic"};
  for (const auto& shim : shims) link.push_back(shim.string());
  link.insert(link.end(), {stem.string() + ".o", "-o", stem.string() + ".so", "-lm"});
  run_tool("native kernel link", link);
}

std::shared_ptr<NativeModule> load_design_module(const std::string& design,
                                                 const std::map<std::string, std::string>& defines,
                                                 NativeBuild build) {
  return load_kernel_module(threefold_source_dir() / "kernels" / "stereo" / (design + ".cl"),
                            defines, build);
}

std::shared_ptr<NativeModule> load_kernel_module(const std::filesystem::path& source,
                                                 const std::map<std::string, std::string>& defines,
                                                 NativeBuild build) {
  if (!std::filesystem::exists(source))
    throw std::runtime_error(fmt::format("{}: no such kernel file", source.string()));
  const auto shim = threefold_source_dir() / "model" / "native" / "channel_shim.c";
  const bool timed = build == NativeBuild::timed;
  const auto data = model_data_dir();
  // The salt names what the build adds beyond the sources (the launch entries).
  std::string text = read_text_file(source) + read_text_file(shim) + "tf_launch entries";
  if (timed)
    for (const char* file : {"stratixv_costs.json", "device_5SGXEA7N2F45C2.json"})
      text += read_text_file(data / file);
  for (const auto& [name, value] : defines) text += fmt::format(" -D{}={}", name, value);
  const std::string key =
      fmt::format("model-{}-{}-{:016x}", source.stem().string(), timed ? "timed" : "untimed",
                  kernel_sources_hash(content_hash(text)));
  return SharedObject::load_or_build("model", key, [&](const std::filesystem::path& stem) {
    KernelIr ir = compile_kernel_ir(source, defines);
    if (timed) {
      const CostModel costs = CostModel::load(data / "stratixv_costs.json");
      const Device device = Device::load(data / "device_5SGXEA7N2F45C2.json");
      const DesignEstimate estimate =
          estimate_module(source.stem().string(), *ir.module, costs, device);
      instrument_for_timing(*ir.module, estimate);
    }
    add_launch_entries(*ir.module);
    retarget_to_host(*ir.module);
    compile_to_shared_object(*ir.module, stem, {shim});
  });
}

}  // namespace threefold::model
