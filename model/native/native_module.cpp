#include "native/native_module.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <llvm/Bitcode/BitcodeWriter.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/Module.h>
#include <llvm/Support/FileSystem.h>
#include <llvm/Support/raw_ostream.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <mutex>
#include <stdexcept>

#include "cycle/instrument.hpp"
#include "estimator/cost_model.hpp"
#include "estimator/estimate.hpp"
#include "frontend/kernel_ir.hpp"
#include "golden/golden_library.hpp"

namespace threefold::model {
namespace {

constexpr const char* host_triple = "x86_64-pc-linux-gnu";
constexpr const char* host_data_layout =
    "e-m:e-p270:32:32-p271:32:32-p272:64:64-i64:64-f80:128-n8:16:32:64-S128";

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void run(const std::string& command, const std::filesystem::path& log) {
  if (std::system((command + " > '" + log.string() + "' 2>&1").c_str()) != 0)
    throw std::runtime_error(fmt::format("model build failed:\n{}\n{}", command, read_text(log)));
}

// The SPIR target's calling conventions mean nothing to the host's code generator. Unwind
// tables let the runtime end a deadlocked kernel by throwing through its frames.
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

}  // namespace

std::shared_ptr<NativeModule> NativeModule::load(const std::string& design,
                                                 const std::map<std::string, std::string>& defines,
                                                 NativeBuild build) {
  return load_source(threefold_source_dir() / "kernels" / "stereo" / (design + ".cl"), defines,
                     build);
}

std::shared_ptr<NativeModule> NativeModule::load_source(
    const std::filesystem::path& source, const std::map<std::string, std::string>& defines,
    NativeBuild build) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<NativeModule>> loaded;
  const std::lock_guard lock(mutex);
  if (!std::filesystem::exists(source))
    throw std::runtime_error(fmt::format("{}: no such kernel file", source.string()));
  const auto root = threefold_source_dir();
  const auto shim = root / "model" / "native" / "channel_shim.c";
  const bool timed = build == NativeBuild::timed;
  const auto data = model_data_dir();
  std::string text = read_text(source) + read_text(shim);
  if (timed)
    for (const char* file : {"stratixv_costs.json", "device_5SGXEA7N2F45C2.json"})
      text += read_text(data / file);
  for (const auto& [name, value] : defines) text += fmt::format(" -D{}={}", name, value);
  uint64_t seed = 1469598103934665603ull;
  for (unsigned char c : text) seed = (seed ^ c) * 1099511628211ull;
  const std::string key = fmt::format("model-{}-{}-{:016x}", source.stem().string(),
                                      timed ? "timed" : "untimed", kernel_sources_hash(seed));
  if (auto existing = loaded[key].lock()) return existing;

  const auto dir = threefold_cache_dir() / "model";
  std::filesystem::create_directories(dir);
  const auto library = dir / (key + ".so");
  if (!std::filesystem::exists(library)) {
    const auto stem = dir / fmt::format("{}.{}", key, getpid());
    KernelIr ir = compile_kernel_ir(source, defines);
    if (timed) {
      const CostModel costs = CostModel::load(data / "stratixv_costs.json");
      const Device device = Device::load(data / "device_5SGXEA7N2F45C2.json");
      const DesignEstimate estimate =
          estimate_module(source.stem().string(), *ir.module, costs, device);
      instrument_for_timing(*ir.module, estimate);
    }
    retarget_to_host(*ir.module);
    {
      std::error_code error;
      llvm::raw_fd_ostream out(stem.string() + ".bc", error, llvm::sys::fs::OF_None);
      if (error) throw std::runtime_error(fmt::format("{}.bc: {}", stem.string(), error.message()));
      llvm::WriteBitcodeToFile(*ir.module, out);
    }
    const std::string log = stem.string() + ".log";
    run(fmt::format("llc-15 -O2 -relocation-model=pic -filetype=obj '{0}.bc' -o '{0}.o'",
                    stem.string()),
        log);
    run(fmt::format("gcc -O2 -fPIC -fexceptions -shared '{1}' '{0}.o' -o '{0}.so'", stem.string(),
                    shim.string()),
        log);
    std::filesystem::rename(stem.string() + ".so", library);
    for (const char* ext : {".bc", ".o", ".log"}) std::filesystem::remove(stem.string() + ext);
  }
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle)
    throw std::runtime_error(fmt::format("{}: cannot load: {}", library.string(), dlerror()));
  std::shared_ptr<NativeModule> module(new NativeModule(library, handle));
  loaded[key] = module;
  return module;
}

NativeModule::~NativeModule() {
  if (handle_) dlclose(handle_);
}

void* NativeModule::symbol(const char* name) const {
  void* address = dlsym(handle_, name);
  if (!address) throw std::runtime_error(fmt::format("{}: no symbol {}", path_.string(), name));
  return address;
}

}  // namespace threefold::model
