#pragma once
// A launch's arguments laid out as the native builds' entry points take them
// (`tf_launch.<kernel>(void** args)`, golden C++'s `tf_launch_<kernel>`: args[i] points at
// parameter i's value), shared by every backend that runs native kernel code in this process.
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "backends/kernel_backend.hpp"

namespace threefold {

class NativeArguments {
 public:
  // `pipe_address(name)` gives the identity of a host pipe argument.
  NativeArguments(const std::vector<KernelArg>& args,
                  const std::function<void*(const std::string&)>& pipe_address);
  void** pointers() { return pointers_.data(); }

 private:
  // Values aligned for any vector load the kernel makes.
  struct alignas(64) Slot {
    std::byte bytes[128];
  };
  std::vector<Slot> slots_;
  std::vector<std::unique_ptr<std::byte[]>> locals_;  // one __local buffer per argument
  std::vector<void*> pointers_;
};

// The launches a portability-header build has been given and not run yet, run in launch order
// at run_all() (the seam's queues are in order; these builds run one kernel at a time, in
// dataflow order).
class NativeLaunchQueue {
 public:
  using Entry = void(void**);
  // Refuses an NDRange launch: the portability header's kernels are single work-items.
  void add(const KernelLaunch& launch, Entry* entry,
           const std::function<void*(const std::string&)>& pipe_address);
  void run_all();

 private:
  std::deque<std::pair<Entry*, std::unique_ptr<NativeArguments>>> pending_;
};

}  // namespace threefold
