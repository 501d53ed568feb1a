#include "pocl/pocl_kernels.hpp"

#include <fmt/format.h>

#include "support/content_hash.hpp"
#include "support/source_paths.hpp"
#include "support/text_file.hpp"
#include "pocl/opencl_device.hpp"

namespace threefold {
namespace {

// The program text: the kernel file (and for hostpipes the host's pipe ends) by #include, headed
// by a hash of every file involved, because PoCL's cache keys on the text it is given.
std::string program_source(Design design) {
  const auto root = threefold_source_dir();
  const std::string file = fmt::format("stereo/{}.cl", design_name(design));
  const uint64_t hash = kernel_sources_hash(
      content_hash(read_text_file(root / "host" / "pocl" / "host_pipe_endpoints.cl")));
  std::string source =
      fmt::format("/* threefold sources {:016x} */\n#include \"{}\"\n", hash, file);
  if (design == Design::hostpipes) source += "#include \"pocl/host_pipe_endpoints.cl\"\n";
  return source;
}

int kernels_running_together(Design design) {
  return design == Design::hostpipes ? 3 : design == Design::channels ? 2 : 1;
}

class PoclKernels final : public DesignKernels {
 public:
  PoclKernels(Design design, const KernelConfig& config, PoclMode mode)
      : device_(OpenClDevice::instance()), design_(design), config_(config) {
    const int needed = kernels_running_together(design);
    concurrent_ =
        needed > 1 && (mode == PoclMode::concurrent ||
                       (mode == PoclMode::automatic && device_.compute_units() >= needed));
    std::string options =
        fmt::format("-cl-std=CL2.0 -I{} -I{}", (threefold_source_dir() / "kernels").string(),
                    (threefold_source_dir() / "host").string());
    for (const auto& [name, value] : config.defines())
      options += fmt::format(" -D{}={}", name, value);
    if (design == Design::channels) {
      region_slots_ =
          concurrent_ ? std::max(config.ca2p_depth, 1024) : int(invocation_output_events());
      options +=
          fmt::format(" -D{}={}", concurrent_ ? "TF_REGION_SLOTS" : "TF_RING_SLOTS", region_slots_);
    }
    program_ = device_.program(program_source(design), options);
    for (int i = 0; i < needed; ++i) queues_.push_back(device_.make_queue());
    switch (design) {
      case Design::simple:
        aggregator_ = kernel("polarityAggregatorOpenCLBlock");
        break;
      case Design::combined:
        aggregator_ = kernel("combinedAggregatorOpenCLBlock");
        break;
      case Design::channels:
        aggregator_ = kernel("combinedAggregator");
        producer_ = kernel("combinedPixelProducer");
        channels_ = zeroed_buffer(size_t(max_channels) * (4 + 4 * size_t(region_slots_)));
        break;
      case Design::hostpipes:
        aggregator_ = kernel("polarityAggregatorOpenCLPipe");
        feeder_ = kernel("tf_host_pipe_feeder");
        drain_ = kernel("tf_host_pipe_drain");
        break;
    }
  }

  void simple_aggregate(std::span<const int32_t> events, int scr, bool initialize, bool flush,
                        std::span<int32_t> out) override {
    upload(input_, events);
    ensure(output_, out.size_bytes());
    const int size = int(events.size() / EVENT_STRIDE), deadline = deadline_us(), init = initialize,
              fl = flush;
    set_kernel_args(aggregator_.get(), input_.get(), size, deadline, output_.get(), scr, init, fl);
    run_one(out);
  }

  void combined_aggregate(std::span<const int32_t> events, bool initialize, bool flush,
                          std::span<int32_t> out) override {
    upload(input_, events);
    ensure(output_, out.size_bytes());
    const int size = int(events.size() / PACKED_EVENT_STRIDE), deadline = deadline_us(),
              init = initialize, fl = flush;
    set_kernel_args(aggregator_.get(), input_.get(), size, deadline, output_.get(), init, fl);
    run_one(out);
  }

  void channels_run(std::span<const int32_t> events, bool initialize, bool flush,
                    std::span<int32_t> out) override {
    const size_t size_events = events.size() / PACKED_EVENT_STRIDE;
    if (!concurrent_ && size_events > config_.packet_events)
      throw std::runtime_error(
          "PoCL sequential fallback: packet larger than its rings were sized for");
    upload(input_, events);
    ensure(output_, out.size_bytes());
    const int size = int(size_events), deadline = deadline_us(), init = initialize, fl = flush;
    set_kernel_args(aggregator_.get(), channels_.get(), input_.get(), size, deadline, init, fl);
    set_kernel_args(producer_.get(), channels_.get(), output_.get(), init);
    enqueue_task(queues_[0].get(), aggregator_.get());
    if (!concurrent_) cl_check(clFinish(queues_[0].get()), "clFinish");
    enqueue_task(queues_[concurrent_ ? 1 : 0].get(), producer_.get());
    finish_all();
    read(output_, out);
  }

  void hostpipes_stream(std::span<const int32_t> events, std::span<int32_t> out) override {
    // The host's events plus the end event, streamed by the feeder.
    std::vector<int32_t> stream(events.begin(), events.end());
    stream.insert(stream.end(), {END_MARK, END_MARK, END_MARK, END_MARK});
    const int count = int(stream.size() / 4);
    const int in_capacity = concurrent_ ? HOST_PIPE_DEPTH : count;
    const int out_capacity = concurrent_ ? HOST_PIPE_DEPTH : int(out.size() / 4);
    upload(input_, std::span<const int32_t>(stream));
    ensure(output_, out.size_bytes());
    ClBuffer in_slots = device_.make_buffer(size_t(in_capacity) * 16);
    ClBuffer out_slots = device_.make_buffer(size_t(out_capacity) * 16);
    ClBuffer in_ctl = zeroed_buffer(2), out_ctl = zeroed_buffer(2);
    const int deadline = deadline_us();
    set_kernel_args(feeder_.get(), input_.get(), count, in_slots.get(), in_ctl.get(), in_capacity);
    set_kernel_args(aggregator_.get(), in_slots.get(), in_ctl.get(), in_capacity, out_slots.get(),
                    out_ctl.get(), out_capacity, deadline);
    set_kernel_args(drain_.get(), output_.get(), out_slots.get(), out_ctl.get(), out_capacity);
    cl_kernel order[] = {feeder_.get(), aggregator_.get(), drain_.get()};
    for (int i = 0; i < 3; ++i) {
      enqueue_task(queues_[concurrent_ ? size_t(i) : 0].get(), order[i]);
      if (!concurrent_) cl_check(clFinish(queues_[0].get()), "clFinish");
    }
    finish_all();
    read(output_, out);
  }

  std::string execution_mode() const override {
    const int needed = kernels_running_together(design_);
    if (needed == 1) return fmt::format("PoCL on {}, one kernel per invocation", device_.name());
    if (concurrent_)
      return fmt::format(
          "PoCL on {}, {} kernels concurrently on {} queues (rings of the declared depth)",
          device_.name(), needed, needed);
    return fmt::format(
        "PoCL on {}, SEQUENTIAL FALLBACK ({} worker threads < {} kernels): rings "
        "sized for a whole invocation, declared depths not exercised",
        device_.name(), device_.compute_units(), needed);
  }

 private:
  // The most events one packet can put into ca2p: one per input event, every pixel, the end.
  size_t invocation_output_events() const {
    return config_.packet_events + size_t(NUM_SCR) * config_.params.width * config_.params.height +
           2;
  }
  int deadline_us() const { return int(config_.params.deadline_us); }

  ClKernel kernel(const char* name) const {
    cl_int status;
    ClKernel k(clCreateKernel(program_, name, &status));
    cl_check(status, "clCreateKernel");
    return k;
  }
  void ensure(ClBuffer& buffer, size_t bytes) {
    size_t current = 0;
    if (buffer.get())
      clGetMemObjectInfo(buffer.get(), CL_MEM_SIZE, sizeof current, &current, nullptr);
    if (current < bytes) buffer = device_.make_buffer(bytes);
  }
  void upload(ClBuffer& buffer, std::span<const int32_t> data) {
    ensure(buffer, data.size_bytes());
    if (!data.empty())
      cl_check(clEnqueueWriteBuffer(queues_[0].get(), buffer.get(), CL_TRUE, 0, data.size_bytes(),
                                    data.data(), 0, nullptr, nullptr),
               "clEnqueueWriteBuffer");
  }
  void read(const ClBuffer& buffer, std::span<int32_t> out) {
    cl_check(clEnqueueReadBuffer(queues_[0].get(), buffer.get(), CL_TRUE, 0, out.size_bytes(),
                                 out.data(), 0, nullptr, nullptr),
             "clEnqueueReadBuffer");
  }
  ClBuffer zeroed_buffer(size_t ints) {
    ClBuffer buffer = device_.make_buffer(ints * sizeof(int32_t));
    const std::vector<int32_t> zeros(ints, 0);
    cl_check(clEnqueueWriteBuffer(queues_[0].get(), buffer.get(), CL_TRUE, 0,
                                  ints * sizeof(int32_t), zeros.data(), 0, nullptr, nullptr),
             "clEnqueueWriteBuffer");
    return buffer;
  }
  void run_one(std::span<int32_t> out) {
    enqueue_task(queues_[0].get(), aggregator_.get());
    read(output_, out);
  }
  void finish_all() {
    for (const auto& q : queues_) cl_check(clFinish(q.get()), "clFinish");
  }

  OpenClDevice& device_;
  Design design_;
  KernelConfig config_;
  bool concurrent_ = false;
  cl_program program_ = nullptr;
  std::vector<ClQueue> queues_;
  // Channel regions the channel buffer has room for (kernels number their channels from 0).
  static constexpr int max_channels = 4;
  int region_slots_ = 0;
  ClKernel aggregator_, producer_, feeder_, drain_;
  ClBuffer input_, output_, channels_;
};

}  // namespace

std::unique_ptr<DesignKernels> make_pocl_kernels(Design design, const KernelConfig& config,
                                                 PoclMode mode) {
  return std::make_unique<PoclKernels>(design, config, mode);
}

}  // namespace threefold
