#include "backends/kernel_arguments.hpp"

#include <fmt/format.h>

#include <cstring>
#include <stdexcept>

namespace threefold {

NativeArguments::NativeArguments(const std::vector<KernelArg>& args,
                                 const std::function<void*(const std::string&)>& pipe_address)
    : slots_(args.size()) {
  for (size_t i = 0; i < args.size(); ++i) {
    const KernelArg& arg = args[i];
    Slot& slot = slots_[i];
    void* pointer = nullptr;
    switch (arg.kind) {
      case KernelArg::Kind::buffer:
        pointer = arg.buffer.data();
        break;
      case KernelArg::Kind::local_bytes:
        locals_.push_back(std::make_unique<std::byte[]>(arg.local_bytes));
        pointer = locals_.back().get();
        break;
      case KernelArg::Kind::host_pipe:
        pointer = pipe_address(arg.name);
        break;
      case KernelArg::Kind::value:
        if (arg.value.size() > sizeof slot.bytes)
          throw std::invalid_argument(
              fmt::format("argument {}: {} bytes is too large", i, arg.value.size()));
        std::memcpy(slot.bytes, arg.value.data(), arg.value.size());
        break;
    }
    if (arg.kind != KernelArg::Kind::value) std::memcpy(slot.bytes, &pointer, sizeof pointer);
    pointers_.push_back(slot.bytes);
  }
}

void NativeLaunchQueue::add(const KernelLaunch& launch, Entry* entry,
                            const std::function<void*(const std::string&)>& pipe_address) {
  if (launch.range)
    throw std::logic_error(fmt::format(
        "an NDRange launch of the portability-header kernel {} is not available (its kernels are "
        "single work-items)",
        launch.kernel));
  pending_.emplace_back(entry, std::make_unique<NativeArguments>(launch.args, pipe_address));
}

void NativeLaunchQueue::run_all() {
  while (!pending_.empty()) {
    auto [entry, args] = std::move(pending_.front());
    pending_.pop_front();
    entry(args->pointers());
  }
}

}  // namespace threefold
