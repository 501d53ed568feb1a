#pragma once
// The model build's code: the kernel's IR after the HLS transforms (the same IR the estimator
// reads), retargeted to the host CPU, compiled by llc-15 and loaded into the process. Cached by
// a hash of the kernel sources, the defines and the shim.
#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace threefold::model {

class NativeModule {
 public:
  static std::shared_ptr<NativeModule> load(const std::string& design,
                                            const std::map<std::string, std::string>& defines);
  ~NativeModule();
  void* symbol(const char* name) const;
  template <typename Fn>
  Fn* function(const char* name) const {
    return reinterpret_cast<Fn*>(symbol(name));
  }

 private:
  NativeModule(std::filesystem::path path, void* handle)
      : path_(std::move(path)), handle_(handle) {}
  std::filesystem::path path_;
  void* handle_;
};

}  // namespace threefold::model
