#include "model_ir/ir_backend.hpp"

#include <fmt/format.h>

#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>
#include <utility>

#include "backends/kernel_arguments.hpp"
#include "native/native_module.hpp"
#include "stereo/stereo_config.h"
#include "support/source_paths.hpp"

namespace threefold::model {
namespace {

typedef int Int4 __attribute__((vector_size(16)));
struct Channel;  // the kernels' tf_channel: only its address matters here

// Unbounded queues keyed by channel address. A read of an empty queue means the dataflow order
// is wrong; it returns the end packet (so that the kernel stops) and is reported afterwards.
struct UntimedChannels {
  std::map<const Channel*, std::deque<Int4>> queues;
  std::string error;
};
UntimedChannels& channels() {
  static UntimedChannels state;
  return state;
}

Int4 read_channel(Channel* channel, int /*site*/) {
  auto& queue = channels().queues[channel];
  if (queue.empty()) {
    if (channels().error.empty()) channels().error = "read of an empty channel in dataflow order";
    return Int4{END_MARK, END_MARK, END_MARK, END_MARK};
  }
  const Int4 value = queue.front();
  queue.pop_front();
  return value;
}

void write_channel(Channel* channel, Int4 value, int /*site*/) {
  channels().queues[channel].push_back(value);
}

class IrBackend final : public KernelBackend {
 public:
  explicit IrBackend(const PortableProgram& program)
      : module_(load_kernel_module(threefold_source_dir() / "kernels" / program.file,
                                   program.defines, NativeBuild::untimed)) {
    module_->function<void(Int4(*)(Channel*, int), void (*)(Channel*, Int4, int))>(
        "tf_model_bind_runtime")(read_channel, write_channel);
    channels() = {};  // nothing of an earlier run that failed part way
  }

  void bind_stream(const HostStream& stream) override {
    auto& pipe = pipes_[stream.name];
    pipe = std::make_unique<Pipe>();
    pipe->stream = stream;
    for (size_t at = 0; at + 16 <= stream.input.size(); at += 16)
      write_stream_value(stream.name, std::span(stream.input).subspan(at, 16));
  }

  void launch(const KernelLaunch& launch) override {
    launches_.add(
        launch, module_->function<NativeLaunchQueue::Entry>(("tf_launch." + launch.kernel).c_str()),
        [this](const std::string& name) { return pipe(name).address(); });
  }

  void finish() override {
    launches_.run_all();
    if (!channels().error.empty()) {
      const std::string error = std::exchange(channels().error, "");
      throw std::runtime_error("ir: " + error);
    }
  }

  void write_stream_value(const std::string& name, std::span<const std::byte> value) override {
    Int4 v{};
    std::memcpy(&v, value.data(), std::min(value.size(), sizeof v));
    channels().queues[pipe(name).address()].push_back(v);
  }

  StreamValue read_stream_value(const std::string& name) override {
    finish();
    auto& queue = channels().queues[pipe(name).address()];
    if (queue.empty())
      throw std::runtime_error(
          fmt::format("ir: host pipe {} is empty and every kernel has ended", name));
    StreamValue value{std::vector<std::byte>(sizeof(Int4)), 0};
    std::memcpy(value.bytes.data(), &queue.front(), sizeof(Int4));
    queue.pop_front();
    return value;
  }

  BackendResult wait() override {
    finish();
    BackendResult result;
    for (auto& [channel, queue] : channels().queues) {
      if (queue.empty()) continue;
      const size_t left = queue.size();
      queue.clear();
      throw std::runtime_error(fmt::format("ir: {} values left in a channel", left));
    }
    return result;
  }

  std::string execution_mode() const override {
    return "model IR (after HLS transforms) compiled natively, untimed, dataflow order";
  }

 private:
  // A host pipe as the kernels see it: a tf_channel {depth} whose address names its queue.
  struct Pipe {
    HostStream stream;
    int depth = HOST_PIPE_DEPTH;
    Channel* address() { return reinterpret_cast<Channel*>(&depth); }
  };
  Pipe& pipe(const std::string& name) {
    const auto found = pipes_.find(name);
    if (found == pipes_.end())
      throw std::invalid_argument(fmt::format("ir: host pipe {} was not bound", name));
    return *found->second;
  }

  std::shared_ptr<NativeModule> module_;
  std::map<std::string, std::unique_ptr<Pipe>> pipes_;
  NativeLaunchQueue launches_;
};

}  // namespace

std::unique_ptr<KernelBackend> make_ir_backend(const PortableProgram& program) {
  return std::make_unique<IrBackend>(program);
}

}  // namespace threefold::model
