#include "model_ir/ir_kernels.hpp"

#include <fmt/format.h>

#include <deque>
#include <map>
#include <stdexcept>
#include <utility>

#include "native/native_module.hpp"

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

class IrKernels final : public DesignKernels {
 public:
  IrKernels(Design design, const KernelConfig& config)
      : module_(load_design_module(std::string(design_name(design)), config.defines())),
        deadline_us_(int(config.params.deadline_us)) {
    module_->function<void(Int4(*)(Channel*, int), void (*)(Channel*, Int4, int))>(
        "tf_model_bind_runtime")(read_channel, write_channel);
  }

  void simple_aggregate(std::span<const int32_t> events, int scr, bool initialize, bool flush,
                        std::span<int32_t> out) override {
    module_->function<void(const int*, int, int, int*, int, int, int)>(
        "polarityAggregatorOpenCLBlock")(events.data(), int(events.size() / EVENT_STRIDE),
                                         deadline_us_, out.data(), scr, initialize, flush);
  }

  void combined_aggregate(std::span<const int32_t> events, bool initialize, bool flush,
                          std::span<int32_t> out) override {
    module_->function<void(const int*, int, int, int*, int, int)>("combinedAggregatorOpenCLBlock")(
        events.data(), int(events.size() / PACKED_EVENT_STRIDE), deadline_us_, out.data(),
        initialize, flush);
  }

  void channels_run(std::span<const int32_t> events, bool initialize, bool flush,
                    std::span<int32_t> out) override {
    module_->function<void(const int*, int, int, int, int)>("combinedAggregator")(
        events.data(), int(events.size() / PACKED_EVENT_STRIDE), deadline_us_, initialize, flush);
    module_->function<void(int*, int)>("combinedPixelProducer")(out.data(), initialize);
    check_channels();
  }

  void hostpipes_stream(std::span<const int32_t> events, std::span<int32_t> out) override {
    Channel* host_in = reinterpret_cast<Channel*>(&pipes_[0]);
    Channel* device_out = reinterpret_cast<Channel*>(&pipes_[1]);
    auto& in = channels().queues[host_in];
    for (size_t i = 0; i + 4 <= events.size(); i += 4)
      in.push_back(Int4{events[i], events[i + 1], events[i + 2], events[i + 3]});
    in.push_back(Int4{END_MARK, END_MARK, END_MARK, END_MARK});
    module_->function<void(Channel*, Channel*, int)>("polarityAggregatorOpenCLPipe")(
        host_in, device_out, deadline_us_);
    auto& result = channels().queues[device_out];
    size_t n = 0;
    for (; !result.empty() && 4 * n + 4 <= out.size(); ++n) {
      for (int k = 0; k < 4; ++k) out[4 * n + size_t(k)] = result.front()[k];
      result.pop_front();
    }
    check_channels();
  }

  std::string execution_mode() const override {
    return "model IR (after HLS transforms) compiled natively, untimed, dataflow order";
  }

 private:
  void check_channels() {
    if (!channels().error.empty()) {
      const std::string error = std::exchange(channels().error, "");
      throw std::runtime_error("model: " + error);
    }
    for (const auto& [channel, queue] : channels().queues)
      if (!queue.empty())
        throw std::runtime_error(fmt::format("model: {} events left in a channel", queue.size()));
  }

  std::shared_ptr<NativeModule> module_;
  int deadline_us_;
  int pipes_[2] = {HOST_PIPE_DEPTH, HOST_PIPE_DEPTH};  // the host pipes' tf_channel {depth}
};

}  // namespace

std::unique_ptr<DesignKernels> make_ir_kernels(Design design, const KernelConfig& config) {
  return std::make_unique<IrKernels>(design, config);
}

}  // namespace threefold::model
