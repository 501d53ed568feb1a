#include "runner/testbench_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstring>

#include "frontend/sdk_program.hpp"

namespace threefold::testbench {
namespace {

// "const int" -> "int": the parameter's type as a testbench value is encoded.
std::string value_type_spelling(std::string type) {
  for (const char* qualifier : {"const ", "volatile ", "__private "})
    for (size_t at; (at = type.find(qualifier)) != std::string::npos;)
      type.erase(at, std::strlen(qualifier));
  return type;
}

const model::KernelParam* pipe_param(const model::SdkProgram& program, const std::string& name) {
  for (const model::KernelInfo& k : program.kernels)
    for (const model::KernelParam& p : k.params)
      if (p.name == name && p.kind == model::KernelParam::Kind::pipe) return &p;
  return nullptr;
}

// The local size when the file gives none: reqd_work_group_size, else the runtime's default.
runtime::NdRange range_of(const LaunchSpec& launch, const model::KernelInfo& kernel) {
  runtime::NdRange range;
  range.dimensions = unsigned(launch.global_size.size());
  for (size_t d = 0; d < launch.global_size.size(); ++d) {
    range.global_size[d] = launch.global_size[d];
    if (d < launch.local_size.size())
      range.local_size[d] = launch.local_size[d];
    else if (kernel.reqd_work_group_size && d < kernel.reqd_work_group_size->size())
      range.local_size[d] = (*kernel.reqd_work_group_size)[d];
    else
      range.local_size[d] = runtime::default_local_size(launch.global_size[d]);
  }
  return range;
}

}  // namespace

void fill_buffers(Testbench& testbench, std::map<std::string, std::vector<std::byte>>& buffers) {
  for (BufferSpec& spec : testbench.buffers) buffers[spec.name] = fill_buffer(spec);
}

TestbenchRun run_testbench(Testbench& testbench, const model::SdkProgram& program,
                           KernelBackend& backend, const std::string& target) {
  TestbenchRun run;
  run.target = target;
  fill_buffers(testbench, run.buffers);
  const auto start = std::chrono::steady_clock::now();

  std::map<std::string, uint64_t> expected_bytes;  // per drained stream
  auto bind = [&](const StreamBinding& binding, int value_bytes) {
    HostStream stream;
    stream.name = binding.name;
    stream.host_writes = binding.host_writes;
    stream.value_bytes = value_bytes;
    const std::vector<std::byte>& bytes = run.buffers.at(binding.buffer);
    const uint64_t available = bytes.size() / uint64_t(value_bytes);
    const uint64_t count = binding.count.value_or(available);
    if (count > available)
      throw TestbenchError(
          fmt::format("{}: {} values of {} bytes do not fit buffer '{}' ({} bytes)",
                      binding.place.str(), count, value_bytes, binding.buffer, bytes.size()));
    if (binding.host_writes)
      stream.input.assign(bytes.begin(),
                          bytes.begin() + std::ptrdiff_t(count * uint64_t(value_bytes)));
    stream.count = count;
    expected_bytes[binding.name] = count * uint64_t(value_bytes);
    backend.bind_stream(stream);
  };
  for (const StreamBinding& pipe : testbench.host_pipes) {
    const model::KernelParam* param = pipe_param(program, pipe.name);
    if (!param)
      throw TestbenchError(
          fmt::format("{}: no kernel has a host pipe '{}'", pipe.place.str(), pipe.name));
    bind(pipe, int(param->pointee_bytes));
  }
  for (const StreamBinding& io : testbench.io_channels) {
    const model::ChannelInfo* channel = nullptr;
    for (const model::ChannelInfo& c : program.channels)
      if (c.io == io.name) channel = &c;
    if (!channel)
      throw TestbenchError(fmt::format("{}: no channel has io(\"{}\")", io.place.str(), io.name));
    bind(io, int(channel->payload_bytes));
  }

  for (const LaunchSpec& spec : testbench.launches) {
    const model::KernelInfo* kernel = program.kernel(spec.kernel);
    KernelLaunch launch;
    launch.kernel = spec.kernel;
    launch.queue = spec.queue;
    if (!spec.global_size.empty() && !kernel->single_work_item())
      launch.range = range_of(spec, *kernel);
    for (size_t i = 0; i < spec.args.size(); ++i) {
      const ArgValue& value = spec.args[i];
      const model::KernelParam& param = kernel->params.at(i);
      KernelArg arg;
      switch (value.kind) {
        case ArgValue::Kind::buffer: {
          arg.kind = KernelArg::Kind::buffer;
          arg.name = value.buffer;
          arg.element_bytes = uint64_t(testbench.buffer(value.buffer)->type.bytes());
          std::vector<std::byte>& bytes = run.buffers.at(value.buffer);
          arg.buffer = std::span<std::byte>(bytes);
          break;
        }
        case ArgValue::Kind::scalar:
        case ArgValue::Kind::vector: {
          arg.kind = KernelArg::Kind::value;
          const auto type = ElementType::parse(value_type_spelling(param.type));
          if (!type)
            throw TestbenchError(
                fmt::format("{}: parameter '{}' has type {}, which a testbench "
                            "cannot give a value yet",
                            value.place.str(), param.name, param.type));
          arg.value = encode_value(*type, value.values, value.place);
          break;
        }
        case ArgValue::Kind::local_bytes:
          arg.kind = KernelArg::Kind::local_bytes;
          arg.local_bytes = value.local_bytes;
          break;
        case ArgValue::Kind::host_pipe:
          arg.kind = KernelArg::Kind::host_pipe;
          arg.name = value.buffer;
          break;
      }
      launch.args.push_back(std::move(arg));
    }
    backend.launch(launch);
    if (spec.wait) backend.barrier();
  }
  run.result = backend.wait();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.execution_mode = backend.execution_mode();

  auto collect = [&](const StreamBinding& binding) {
    if (binding.host_writes) return;
    const std::vector<std::byte>& got = run.result.stream_outputs[binding.name];
    std::vector<std::byte>& into = run.buffers.at(binding.buffer);
    std::copy(got.begin(), got.begin() + std::ptrdiff_t(std::min(got.size(), into.size())),
              into.begin());
    if (got.size() < expected_bytes[binding.name])
      run.result.warnings.push_back(
          fmt::format("{}: '{}' delivered {} of the {} bytes the host reads into buffer '{}'",
                      binding.place.str(), binding.name, got.size(), expected_bytes[binding.name],
                      binding.buffer));
  };
  for (const StreamBinding& pipe : testbench.host_pipes) collect(pipe);
  for (const StreamBinding& io : testbench.io_channels) collect(io);
  return run;
}

}  // namespace threefold::testbench
