#include "golden/golden_backend.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "backends/kernel_arguments.hpp"
#include "golden/golden_library.hpp"
#include "hls/golden_runtime.hpp"

namespace threefold {
namespace {

class GoldenBackend final : public KernelBackend {
 public:
  explicit GoldenBackend(const PortableProgram& program) : library_(load_golden_library(program)) {}

  void bind_stream(const HostStream& stream) override {
    Pipe& pipe = pipes_[stream.name];
    pipe.stream = stream;
    pipe.bytes.bytes = stream.input;
  }

  void launch(const KernelLaunch& launch) override {
    launches_.add(
        launch,
        library_->function<NativeLaunchQueue::Entry>(("tf_launch_" + launch.kernel).c_str()),
        [this](const std::string& name) { return static_cast<void*>(&pipe(name).bytes); });
  }

  void finish() override { launches_.run_all(); }

  void write_stream_value(const std::string& name, std::span<const std::byte> value) override {
    auto& bytes = pipe(name).bytes.bytes;
    bytes.insert(bytes.end(), value.begin(), value.end());
  }

  StreamValue read_stream_value(const std::string& name) override {
    finish();
    Pipe& p = pipe(name);
    const size_t n = size_t(p.stream.value_bytes);
    if (p.read_at + n > p.bytes.bytes.size())
      throw std::runtime_error(
          fmt::format("golden: host pipe {} is empty and every kernel has ended", name));
    StreamValue value{
        {p.bytes.bytes.begin() + long(p.read_at), p.bytes.bytes.begin() + long(p.read_at + n)}, 0};
    p.read_at += n;
    return value;
  }

  BackendResult wait() override {
    finish();
    BackendResult result;
    const int channels = library_->function<int()>("tf_golden_channel_count")();
    for (int i = 0; i < channels; ++i) {
      size_t size = 0, max_fill = 0;
      const char* name = library_->function<const char*(int, size_t*, size_t*)>(
          "tf_golden_channel")(i, &size, &max_fill);
      if (size != 0)
        throw std::runtime_error(fmt::format("golden: {} values left in channel {}", size, name));
      if (max_fill > 0) result.channel_max_fill[name] = int(max_fill);
    }
    for (auto& [name, p] : pipes_)
      if (!p.stream.host_writes) result.stream_outputs[name] = p.bytes.bytes;
    return result;
  }

  std::string execution_mode() const override {
    return "golden C++, dataflow order, unbounded channels";
  }

 private:
  struct Pipe {
    HostStream stream;
    golden::HostPipeBytes bytes;
    size_t read_at = 0;
  };
  Pipe& pipe(const std::string& name) {
    const auto found = pipes_.find(name);
    if (found == pipes_.end())
      throw std::invalid_argument(fmt::format("golden: host pipe {} was not bound", name));
    return found->second;
  }

  std::shared_ptr<SharedObject> library_;
  std::map<std::string, Pipe> pipes_;
  NativeLaunchQueue launches_;
};

}  // namespace

std::unique_ptr<KernelBackend> make_golden_backend(const PortableProgram& program) {
  return std::make_unique<GoldenBackend>(program);
}

}  // namespace threefold
