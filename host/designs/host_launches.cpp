#include "designs/host_launches.hpp"

#include <cstring>
#include <span>

namespace threefold {

KernelArg buffer_arg(std::vector<int32_t>& data, const char* name) {
  KernelArg arg;
  arg.kind = KernelArg::Kind::buffer;
  arg.buffer = std::as_writable_bytes(std::span(data));
  arg.name = name;
  arg.element_bytes = sizeof(int32_t);
  return arg;
}

KernelArg input_arg(std::vector<int32_t>& data, const char* name) {
  KernelArg arg = buffer_arg(data, name);
  arg.direction = KernelArg::Direction::to_device;
  return arg;
}

KernelArg output_arg(std::vector<int32_t>& data, const char* name) {
  KernelArg arg = buffer_arg(data, name);
  arg.direction = KernelArg::Direction::from_device;
  return arg;
}

KernelArg int_arg(int32_t value) {
  KernelArg arg;
  arg.value.resize(sizeof value);
  std::memcpy(arg.value.data(), &value, sizeof value);
  return arg;
}

KernelArg pipe_arg(const char* name) {
  KernelArg arg;
  arg.kind = KernelArg::Kind::host_pipe;
  arg.name = name;
  return arg;
}

KernelLaunch task(std::string kernel, std::vector<KernelArg> args, int queue) {
  KernelLaunch launch;
  launch.kernel = std::move(kernel);
  launch.args = std::move(args);
  launch.queue = queue;
  return launch;
}

}  // namespace threefold
