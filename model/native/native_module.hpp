#pragma once
// The model build's code: the kernel's IR after the HLS transforms (the same IR the estimator
// reads), retargeted to the host CPU, compiled by llc-15 and loaded into the process. The timed
// build is first instrumented with the estimator's timing (cycle/instrument.hpp). Cached by a
// hash of the kernel sources, the defines, the build and the shim.
#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace threefold::model {

enum class NativeBuild { untimed, timed };

class NativeModule {
 public:
  // A design of kernels/stereo/.
  static std::shared_ptr<NativeModule> load(const std::string& design,
                                            const std::map<std::string, std::string>& defines,
                                            NativeBuild build = NativeBuild::untimed);
  // Any kernel file (tests, users' own kernels).
  static std::shared_ptr<NativeModule> load_source(
      const std::filesystem::path& source, const std::map<std::string, std::string>& defines,
      NativeBuild build);
  ~NativeModule();
  void* symbol(const char* name) const;
  template <typename Fn>
  Fn* function(const char* name) const {
    return reinterpret_cast<Fn*>(symbol(name));
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  NativeModule(std::filesystem::path path, void* handle)
      : path_(std::move(path)), handle_(handle) {}
  std::filesystem::path path_;
  void* handle_;
};

}  // namespace threefold::model
