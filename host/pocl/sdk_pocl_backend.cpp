#include "pocl/sdk_pocl_backend.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <llvm/IR/Module.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "backends/unread_channels.hpp"
#include "pocl/opencl_device.hpp"
#include "pocl/sdk_pocl_analysis.hpp"
#include "pocl/sdk_pocl_rings.hpp"
#include "pocl/sdk_pocl_source.hpp"
#include "runtime/thread_runtime.hpp"

namespace threefold {
namespace {

using Clock = std::chrono::steady_clock;
using ClEvent = ClHandle<cl_event, clReleaseEvent>;

constexpr uint64_t default_ring_values = 4096;
constexpr int max_worker_threads = 256;
constexpr auto poll_interval = std::chrono::milliseconds(1);
// A settled state must hold this long, seen twice, before the run calls it an end or a deadlock.
constexpr auto settle_time = std::chrono::milliseconds(10);
// How long stopped kernels get to return (their waiting operations return at once).
constexpr auto stop_grace = std::chrono::seconds(1);

// What a single-work-item kernel with compute units may not ask: PoCL would answer for its
// unit's work-group, golden for one work-item.
constexpr const char* per_unit_questions[] = {"get_global_id",        "get_group_id",
                                              "get_global_size",      "get_num_groups",
                                              "get_global_linear_id", "get_work_dim"};

std::string values(uint64_t n) { return fmt::format("{} value{}", n, n == 1 ? "" : "s"); }

// A kernel the run enqueues: a testbench launch, or an autorun kernel's wrapper.
struct Invocation {
  std::string name;  // for reports
  const model::KernelInfo* kernel = nullptr;
  bool autorun = false;
  int queue = 0;               // the testbench's queue (launches)
  int phase = 0;               // launches of a later phase wait for every earlier one (barrier)
  int spinning = 1;            // work-groups that may wait on rings at the same time
  bool known_contexts = true;  // false: an NDRange, whose running work-groups PoCL does not say
  bool direct = false;         // the user's kernel itself, not a wrapper: it touches no ring
  KernelLaunch launch;
  ClKernel object;
  ClEvent event;
};

// Everything the OpenCL runtime holds during a run: leaked on purpose when a kernel did not
// return after the stop (it may still touch the rings, and releasing would wait for it).
struct Run {
  cl_program program = nullptr;
  ClQueue control;
  std::map<int, ClQueue> queues;  // by testbench queue
  std::vector<ClQueue> autorun_queues;
  std::map<std::byte*, ClBuffer> buffers;
  std::unique_ptr<PoclRings> rings;
  std::vector<Invocation> invocations;  // autorun wrappers first, then launches in order
};

// How many runs left kernels running: their programs are not reused (a stray kernel reads the
// program's ring pointer, which the next run's setup would change).
int abandoned_runs = 0;

OpenClDevice& device_with_threads(int needed) {
  const char* before = std::getenv("POCL_MAX_PTHREAD_COUNT");
  // The seed designs' default (4) stays the least, so they still run concurrently afterwards.
  setenv("POCL_MAX_PTHREAD_COUNT", std::to_string(std::max(needed, 4)).c_str(), 0);
  OpenClDevice& device = OpenClDevice::instance();
  if (device.compute_units() < needed)
    throw std::runtime_error(fmt::format(
        "pocl: this run needs {} PoCL worker threads (one per work-group that may wait on a "
        "channel at the same time, plus one), but the platform has {}: POCL_MAX_PTHREAD_COUNT "
        "was {} before PoCL started, and PoCL reads it once per process. Set "
        "POCL_MAX_PTHREAD_COUNT={} or more",
        needed, device.compute_units(),
        before ? fmt::format("{} in the environment", before)
               : std::string("set lower by an earlier OpenCL run in this process"),
        needed));
  cl_device_svm_capabilities svm = 0;
  clGetDeviceInfo(device.device(), CL_DEVICE_SVM_CAPABILITIES, sizeof svm, &svm, nullptr);
  if (!(svm & CL_DEVICE_SVM_FINE_GRAIN_BUFFER) || !(svm & CL_DEVICE_SVM_ATOMICS))
    throw std::runtime_error(fmt::format(
        "pocl: the OpenCL device {} lacks fine-grained shared virtual memory with atomics, "
        "which the channels' rings need",
        device.name()));
  return device;
}

// The build log, said plainly when it is a construct PoCL's clang refuses.
std::string build_failure(const std::string& what, const std::string& file) {
  if (what.find("local address space") != std::string::npos)
    return fmt::format(
        "pocl: {}: a __local variable declared in a helper function (aoc inlines helpers; "
        "PoCL's clang refuses them outside a kernel), not supported on the pocl target:\n{}",
        file, what);
  return fmt::format("pocl: PoCL could not build {}:\n{}", file, what);
}

// PoCL runs the kernels in this process: an integer division by zero there is SIGFPE, which
// would kill threefold without a word. The handler says what happened (prepared beforehand:
// a handler may only write) and exits with status 1.
std::string sigfpe_message;

extern "C" void report_sigfpe(int) {
  const ssize_t written = write(STDERR_FILENO, sigfpe_message.data(), sigfpe_message.size());
  (void)written;
  _exit(1);
}

class SigfpeReport {
 public:
  explicit SigfpeReport(const std::vector<std::string>& kernels) {
    sigfpe_message = fmt::format(
        "threefold: pocl: a kernel raised SIGFPE (an integer division by zero, or the signed "
        "minimum divided by -1) while {} ran; PoCL cannot say which kernel or line: golden and "
        "the model name them\n",
        fmt::join(kernels, ", "));
    struct sigaction action {};
    action.sa_handler = report_sigfpe;
    sigemptyset(&action.sa_mask);
    sigaction(SIGFPE, &action, &previous_);
  }
  ~SigfpeReport() { sigaction(SIGFPE, &previous_, nullptr); }
  SigfpeReport(const SigfpeReport&) = delete;
  SigfpeReport& operator=(const SigfpeReport&) = delete;

 private:
  struct sigaction previous_ {};
};

cl_int status_of(const Invocation& invocation) {
  cl_int status = CL_QUEUED;
  cl_check(clGetEventInfo(invocation.event.get(), CL_EVENT_COMMAND_EXECUTION_STATUS, sizeof status,
                          &status, nullptr),
           "clGetEventInfo");
  return status;
}

class SdkPoclBackend final : public KernelBackend {
 public:
  SdkPoclBackend(const model::SdkSource& source, std::chrono::milliseconds timeout)
      : source_(source),
        module_(model::compile_sdk_source(source)),
        facts_(analyse_for_pocl(module_)),
        timeout_(timeout) {}

  ~SdkPoclBackend() override {
    if (run_ && run_->rings && !stopped_) {
      try {
        stop(stop_grace);  // a failure left kernels running
      } catch (...) {
        abandon_ = true;
      }
    }
    if (run_ && abandon_) {
      ++abandoned_runs;
      (void)run_.release();  // kernels still running may use all of it
    }
  }

  std::string execution_mode() const override {
    return fmt::format(
        "PoCL, the {} file between a prelude and a generated epilogue, {} command "
        "queue{} running together, channels and host pipes as rings in shared virtual memory",
        module_.rewritten_files.empty() ? "unmodified"
                                        : "user's (helpers' __local arrays static __global)",
        queue_count_, queue_count_ == 1 ? "" : "s");
  }

  void bind_stream(const HostStream& stream) override { streams_.push_back(stream); }

  void launch(const KernelLaunch& launch) override {
    const model::KernelInfo* kernel = program().kernel(launch.kernel);
    if (!kernel) throw std::invalid_argument("no kernel " + launch.kernel);
    if (kernel->autorun)
      throw std::invalid_argument(fmt::format(
          "kernel {} is autorun: it starts by itself and is not launched", launch.kernel));
    Invocation invocation;
    invocation.name = launch.kernel;
    invocation.kernel = kernel;
    invocation.queue = launch.queue;
    invocation.phase = phase_;
    invocation.launch = launch;
    const PoclKernelUse& use = facts_.kernels[launch.kernel];
    invocation.direct = !use.channels;
    if (launch.range) {
      if (use.compute_id)
        throw std::invalid_argument(fmt::format(
            "pocl: kernel {} is launched as an NDRange and calls get_compute_id(), not supported "
            "on the pocl target (golden, ir and the model give work-group g the compute unit g mod "
            "N; PoCL has no compute units to answer with)",
            launch.kernel));
      const runtime::NdRange& range = *launch.range;
      uint64_t groups = 1;
      for (unsigned d = 0; d < range.dimensions; ++d)
        groups *= range.global_size[d] / std::max<uint64_t>(range.local_size[d], 1);
      // Work-groups waiting on rings need a thread each; others finish on any thread.
      invocation.spinning = use.channels ? int(std::min<uint64_t>(groups, max_worker_threads)) : 1;
      invocation.known_contexts = false;
    } else {
      check_compute_units(*kernel);
      invocation.spinning = kernel->total_compute_units();
    }
    if (!invocation.direct) refuse_shared_locals(invocation);
    pending_.push_back(std::move(invocation));
  }

  // The device keeps the order: a later launch's wait list holds every earlier phase's events.
  void barrier() override { ++phase_; }

  BackendResult wait() override {
    std::vector<std::string> names;
    for (const model::KernelInfo& k : program().kernels)
      if (k.autorun) names.push_back(k.name + " (autorun)");
    for (const Invocation& invocation : pending_) names.push_back(invocation.name);
    const SigfpeReport sigfpe(names);
    run_ = std::make_unique<Run>();
    Run& run = *run_;
    std::vector<PoclRingSpec> specs = ring_specs();
    OpenClDevice& device = device_with_threads(worker_threads());

    PoclProgramSource text = make_pocl_program_source(source_, module_);
    if (abandoned_runs > 0)
      text.text += fmt::format("/* after {} abandoned runs */\n", abandoned_runs);
    try {
      run.program = device.program(text.text, text.options);
    } catch (const OpenClError& e) {
      throw std::runtime_error(build_failure(e.what(), source_.file.filename().string()));
    }

    run.rings = std::make_unique<PoclRings>(device.context(), std::move(specs));
    for (const HostStream& stream : streams_)
      if (stream.host_writes) run.rings->push(ring_of_stream(stream.name), stream.input);
    run.control = device.make_queue();

    // The autorun kernels start with the program, then the launches in order. The timeout
    // counts from here, as golden's counts from its threads' start (not the build).
    const auto start = Clock::now();
    for (const model::KernelInfo& k : program().kernels) {
      if (!k.autorun) continue;
      check_compute_units(k);
      Invocation invocation;
      invocation.name = k.name + " (autorun)";
      invocation.kernel = &k;
      invocation.autorun = true;
      invocation.spinning = k.total_compute_units();
      refuse_shared_locals(invocation);
      invocation.object = make_kernel(pocl_autorun_wrapper(k.name), true);
      run.autorun_queues.push_back(device.make_queue());
      enqueue_units(run.autorun_queues.back().get(), invocation, {});
      run.invocations.push_back(std::move(invocation));
    }
    for (Invocation& pending : pending_) {
      Invocation& invocation = run.invocations.emplace_back(std::move(pending));
      invocation.object = invocation.direct
                              ? make_kernel(invocation.launch.kernel, false)
                              : make_kernel(pocl_launch_wrapper(invocation.launch.kernel), true);
      set_arguments(device, invocation);
      auto [queue, fresh] = run.queues.try_emplace(invocation.queue);
      if (fresh) queue->second = device.make_queue();
      std::vector<cl_event> after;
      for (const Invocation& earlier : run.invocations)
        if (!earlier.autorun && earlier.phase < invocation.phase)
          after.push_back(earlier.event.get());
      if (invocation.launch.range)
        enqueue_range(queue->second.get(), invocation, after);
      else
        enqueue_units(queue->second.get(), invocation, after);
    }
    pending_.clear();
    queue_count_ = int(run.queues.size() + run.autorun_queues.size());
    for (auto& [number, queue] : run.queues) cl_check(clFlush(queue.get()), "clFlush");

    supervise(start + timeout_);

    BackendResult result;
    for (auto& [data, buffer] : run.buffers)
      if (const size_t bytes = buffer_bytes_[data]; bytes > 0)
        cl_check(clEnqueueReadBuffer(run.control.get(), buffer.get(), CL_TRUE, 0, bytes, data, 0,
                                     nullptr, nullptr),
                 "clEnqueueReadBuffer");
    for (const HostStream& stream : streams_)
      if (!stream.host_writes)
        result.stream_outputs[stream.name] =
            run.rings->pop(ring_of_stream(stream.name), stream.count);
    std::vector<UnreadChannel> left;
    for (size_t i = 0; i < run.rings->size(); ++i) {
      const PoclRingState state = run.rings->state(i);
      if (state.fill() > 0) {
        result.warnings.push_back(
            fmt::format("channel {}: {} left", run.rings->spec(i).name, values(state.fill())));
        if (const auto depth = declared_depth(program(), run.rings->spec(i).name))
          left.push_back(unread(run.rings->spec(i).name, *depth, state.fill(), ring_channels_[i],
                                run.invocations));
      }
      result.channel_max_fill[run.rings->spec(i).name] = int(state.max_fill);
    }
    // Rings round the depth up to a power of two (backends/unread_channels.hpp).
    if (const auto beyond = beyond_depth(std::move(left)); !beyond.empty())
      throw runtime::DeadlockError(board_deadlock_report(
          beyond, "PoCL's rings round depths up, and writers here did not stop"));
    result.warnings.insert(result.warnings.end(), late_warnings_.begin(), late_warnings_.end());
    return result;
  }

 private:
  const model::SdkProgram& program() const { return module_.program; }

  UnreadChannel unread(const std::string& element, int depth, size_t values,
                       const std::string& channel,
                       const std::vector<Invocation>& invocations) const {
    std::set<std::string> launched;
    for (const Invocation& invocation : invocations) launched.insert(invocation.kernel->name);
    std::vector<ChannelEnd> ends;
    for (const PoclChannelSite& site : facts_.sites)
      if (site.channel == channel)
        ends.push_back({site.function, fmt::format("{}:{}", site.file, site.line), site.read,
                        launched.count(site.function) > 0});
    return unread_channel(element, depth, values, ends);
  }

  // Refuses what PoCL would answer per compute unit and golden per work-item.
  void check_compute_units(const model::KernelInfo& kernel) {
    if (kernel.total_compute_units() <= 1) return;
    const PoclKernelUse& use = facts_.kernels[kernel.name];
    for (const char* question : per_unit_questions)
      if (use.work_item_functions.count(question))
        throw std::invalid_argument(fmt::format(
            "pocl: kernel {} has num_compute_units and calls {}(), not supported on the pocl "
            "target (its compute units run as work-groups of one work-item there; golden "
            "answers as one work-item)",
            kernel.name, question));
  }

  // A kernel that touches channels runs inside a wrapper kernel, and PoCL gives only the
  // enqueued kernel's own __local variables storage per work-group: the called kernel's are
  // shared by every work-group that runs at once, and results would depend on PoCL's threads.
  // Refused where more than one work-group of the kernel can run at once.
  void refuse_shared_locals(const Invocation& invocation) const {
    const PoclKernelUse& use = facts_.kernels.at(invocation.kernel->name);
    if (use.local_variables.empty()) return;
    std::string why;
    if (invocation.launch.range && invocation.spinning > 1)
      why = "an NDRange launch of several work-groups";
    else if (!invocation.launch.range && invocation.kernel->total_compute_units() > 1)
      why = "its compute units";
    else
      for (const Invocation& other : pending_)
        if (other.kernel == invocation.kernel && other.phase == invocation.phase)
          why = "a second launch of it in the same phase";
    if (why.empty()) return;
    throw std::invalid_argument(fmt::format(
        "pocl: kernel {} uses channels and the __local variable {}, and {} would run work-groups "
        "that share it on the pocl target (PoCL runs a kernel with channels inside a wrapper "
        "kernel and keeps the called kernel's __local variables once for all work-groups); "
        "__local pointer arguments work, and so do __local variables in kernels without channels",
        invocation.kernel->name, *use.local_variables.begin(), why));
  }

  // The channels' elements in declaration order (the epilogue's numbering), then the host pipes.
  std::vector<PoclRingSpec> ring_specs() {
    std::vector<PoclRingSpec> specs;
    for (const model::ChannelInfo& c : program().channels) {
      channel_rings_[c.name] = specs.size();
      for (uint64_t e = 0; e < c.elements(); ++e) {
        specs.push_back({c.element_name(e), uint32_t(c.payload_bytes),
                         std::max<uint64_t>(uint64_t(std::max(c.depth, 1)), default_ring_values)});
        ring_channels_.push_back(c.name);
      }
    }
    auto pipe_ring = [&](const std::string& name) {
      if (io_channel(name) || pipe_rings_.count(name)) return;
      const model::KernelParam* param = pipe_param(name);
      if (!param)
        throw std::invalid_argument(fmt::format("pocl: no host pipe or io channel {}", name));
      pipe_rings_[name] = specs.size();
      specs.push_back({name, uint32_t(param->pointee_bytes), default_ring_values});
      ring_channels_.push_back(name);
    };
    for (const HostStream& stream : streams_) pipe_ring(stream.name);
    for (const Invocation& invocation : pending_)
      for (const KernelArg& arg : invocation.launch.args)
        if (arg.kind == KernelArg::Kind::host_pipe) pipe_ring(arg.name);
    // A host stream's ring holds all of it: the host fills before and drains after the run.
    for (const HostStream& stream : streams_) {
      PoclRingSpec& spec = specs[ring_of_stream(stream.name)];
      if (stream.value_bytes != int(spec.value_bytes))
        throw std::invalid_argument(fmt::format("pocl: {} takes values of {} bytes, not {}",
                                                stream.name, spec.value_bytes, stream.value_bytes));
      const uint64_t count =
          stream.host_writes ? stream.input.size() / spec.value_bytes : stream.count;
      spec.min_capacity = std::max(spec.min_capacity, count);
    }
    return specs;
  }

  const model::ChannelInfo* io_channel(const std::string& name) const {
    for (const model::ChannelInfo& c : program().channels)
      if (c.io == name) return &c;
    return nullptr;
  }

  const model::KernelParam* pipe_param(const std::string& name) const {
    for (const model::KernelInfo& k : program().kernels)
      for (const model::KernelParam& p : k.params)
        if (p.name == name && p.kind == model::KernelParam::Kind::pipe) return &p;
    return nullptr;
  }

  size_t ring_of_stream(const std::string& name) const {
    if (const model::ChannelInfo* c = io_channel(name)) return channel_rings_.at(c->name);
    return pipe_rings_.at(name);
  }

  // One thread per work-group that may wait on a ring at the same time: every autorun compute
  // unit, per queue its widest launch (a queue runs its launches in order), plus one.
  int worker_threads() const {
    int threads = 1;
    for (const model::KernelInfo& k : program().kernels)
      if (k.autorun) threads += k.total_compute_units();
    std::map<int, int> per_queue;
    for (const Invocation& invocation : pending_)
      per_queue[invocation.queue] = std::max(per_queue[invocation.queue], invocation.spinning);
    for (const auto& [queue, widest] : per_queue) threads += widest;
    if (threads > max_worker_threads)
      throw std::invalid_argument(fmt::format(
          "pocl: this run would need {} PoCL worker threads (at most {}): one per work-group "
          "that may wait on a channel at the same time",
          threads, max_worker_threads));
    return threads;
  }

  // A wrapper's first argument is the rings; a kernel enqueued directly has none of its own.
  ClKernel make_kernel(const std::string& name, bool rings) {
    cl_int status;
    ClKernel kernel(clCreateKernel(run_->program, name.c_str(), &status));
    cl_check(status, "clCreateKernel");
    if (rings)
      cl_check(clSetKernelArgSVMPointer(kernel.get(), 0, run_->rings->base()),
               "clSetKernelArgSVMPointer");
    return kernel;
  }

  void set_arguments(OpenClDevice& device, Invocation& invocation) {
    cl_kernel kernel = invocation.object.get();
    const std::vector<KernelArg>& args = invocation.launch.args;
    for (size_t i = 0; i < args.size(); ++i) {
      const KernelArg& arg = args[i];
      const cl_uint index = cl_uint(invocation.direct ? i : i + 1);  // after a wrapper's rings
      switch (arg.kind) {
        case KernelArg::Kind::buffer: {
          cl_mem buffer = buffer_for(device, arg.buffer);
          cl_check(clSetKernelArg(kernel, index, sizeof buffer, &buffer), "clSetKernelArg");
          break;
        }
        case KernelArg::Kind::value:
          cl_check(clSetKernelArg(kernel, index, arg.value.size(), arg.value.data()),
                   "clSetKernelArg");
          break;
        case KernelArg::Kind::local_bytes:
          cl_check(clSetKernelArg(kernel, index, size_t(arg.local_bytes), nullptr),
                   "clSetKernelArg");
          break;
        case KernelArg::Kind::host_pipe: {
          // The prelude's `pipe` parameter: a value of the element type carrying the ring index.
          const model::KernelParam& param = invocation.kernel->params.at(i);
          std::vector<std::byte> value(std::max<uint64_t>(param.pointee_bytes, 1));
          const uint32_t ring = uint32_t(pipe_rings_.at(arg.name));
          if (value.size() < 4 && ring >> (8 * value.size()))
            throw std::invalid_argument(fmt::format(
                "pocl: host pipe {} has {}-byte values, too small to carry its ring's index {}",
                arg.name, value.size(), ring));
          std::memcpy(value.data(), &ring, std::min<size_t>(value.size(), 4));
          cl_check(clSetKernelArg(kernel, index, value.size(), value.data()), "clSetKernelArg");
          break;
        }
      }
    }
  }

  cl_mem buffer_for(OpenClDevice& device, std::span<std::byte> host) {
    auto [it, fresh] = run_->buffers.try_emplace(host.data());
    size_t& bytes = buffer_bytes_[host.data()];
    if (fresh) {
      if (host.empty()) {
        it->second = device.make_buffer(16);
      } else {
        cl_int status;
        it->second =
            ClBuffer(clCreateBuffer(device.context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR,
                                    host.size(), host.data(), &status));
        cl_check(status, "clCreateBuffer");
      }
      bytes = host.size();
    } else if (host.size() != bytes) {
      throw std::invalid_argument("pocl: one buffer bound with two sizes");
    }
    return it->second.get();
  }

  // A single-work-item kernel: one work-group of one work-item per compute unit.
  static void enqueue_units(cl_command_queue queue, Invocation& invocation,
                            const std::vector<cl_event>& after) {
    const model::KernelInfo& k = *invocation.kernel;
    const size_t global[3] = {size_t(k.compute_units[0]), size_t(k.compute_units[1]),
                              size_t(k.compute_units[2])};
    const size_t local[3] = {1, 1, 1};
    const cl_uint dims = global[2] > 1 ? 3 : global[1] > 1 ? 2 : 1;
    cl_event event = nullptr;
    cl_check(clEnqueueNDRangeKernel(queue, invocation.object.get(), dims, nullptr, global, local,
                                    cl_uint(after.size()), after.empty() ? nullptr : after.data(),
                                    &event),
             "clEnqueueNDRangeKernel");
    invocation.event = ClEvent(event);
    cl_check(clFlush(queue), "clFlush");
  }

  static void enqueue_range(cl_command_queue queue, Invocation& invocation,
                            const std::vector<cl_event>& after) {
    const runtime::NdRange& range = *invocation.launch.range;
    size_t offset[3], global[3], local[3];
    for (int d = 0; d < 3; ++d) {
      offset[d] = size_t(range.global_offset[d]);
      global[d] = size_t(range.global_size[d]);
      local[d] = size_t(range.local_size[d]);
    }
    cl_event event = nullptr;
    cl_check(clEnqueueNDRangeKernel(queue, invocation.object.get(), range.dimensions, offset,
                                    global, local, cl_uint(after.size()),
                                    after.empty() ? nullptr : after.data(), &event),
             "clEnqueueNDRangeKernel");
    invocation.event = ClEvent(event);
  }

  // ---- the run, watched from the host -------------------------------------------------------

  // The ring state in which nothing can move unless the host acts: every live work-group waits
  // on a ring that cannot serve it, and no ring operation completed while this was read.
  struct Snapshot {
    uint64_t operations = 0;
    bool launches_running = false;
    int live = 0, blocked_reads = 0, blocked_writes = 0;
    bool operator==(const Snapshot&) const = default;
  };

  // The work-groups running now, and whether a launch is unfinished; nullopt when that is not
  // known (an NDRange running, a kernel about to start). A launch behind an unfinished one on
  // its queue, or in a phase after an unfinished launch's (its wait list), has not started.
  bool live_work_groups(Snapshot& s) const {
    std::vector<cl_int> statuses;
    int earliest_unfinished_phase = std::numeric_limits<int>::max();
    for (const Invocation& invocation : run_->invocations) {
      statuses.push_back(status_of(invocation));
      if (!invocation.autorun && statuses.back() != CL_COMPLETE)
        earliest_unfinished_phase = std::min(earliest_unfinished_phase, invocation.phase);
    }
    std::set<int> busy_queues;
    for (size_t i = 0; i < run_->invocations.size(); ++i) {
      const Invocation& invocation = run_->invocations[i];
      const cl_int status = statuses[i];
      if (status == CL_COMPLETE) continue;
      if (status < 0) return false;
      if (status == CL_RUNNING) {
        if (!invocation.known_contexts) return false;
        s.live += invocation.spinning;
      } else if (invocation.autorun || !(busy_queues.count(invocation.queue) ||
                                         invocation.phase > earliest_unfinished_phase)) {
        return false;
      }
      if (!invocation.autorun) {
        s.launches_running = true;
        busy_queues.insert(invocation.queue);
      }
    }
    return true;
  }

  std::optional<Snapshot> settled() const {
    const PoclRings& rings = *run_->rings;
    Snapshot s;
    s.operations = rings.operations();
    if (!live_work_groups(s)) return std::nullopt;
    for (size_t i = 0; i < rings.size(); ++i) {
      const PoclRingState state = rings.state(i);
      if (state.fill() == 0) s.blocked_reads += state.blocked_reads;
      if (state.fill() == state.capacity) s.blocked_writes += state.blocked_writes;
    }
    if (rings.operations() != s.operations) return std::nullopt;
    if (s.blocked_reads + s.blocked_writes != s.live) return std::nullopt;
    return s;
  }

  bool launches_finished() const {
    for (const Invocation& invocation : run_->invocations)
      if (!invocation.autorun && status_of(invocation) != CL_COMPLETE) return false;
    return true;
  }

  void check_failures() {
    if (const auto error = run_->rings->error()) {
      stop(stop_grace);
      const auto again = run_->rings->error();  // its line is written after its code
      throw std::runtime_error(error_message(again ? *again : *error));
    }
    for (const Invocation& invocation : run_->invocations)
      if (const cl_int status = status_of(invocation); status < 0) {
        stop(stop_grace);
        throw std::runtime_error(fmt::format("pocl: kernel {} failed: {} ({})", invocation.name,
                                             opencl_error_name(status), status));
      }
  }

  std::string error_message(const PoclRings::Error& error) const {
    const std::string file = source_.file.filename().string();
    if (error.code == pocl_error_unknown_ring)
      return fmt::format(
          "pocl: a channel or pipe operation at {}:{} names a ring the program does not have "
          "({}): a channel address outside every declared channel, or a pipe argument that is "
          "not a host pipe",
          file, error.line, error.value);
    return fmt::format(
        "pocl: a channel or pipe operation at {}:{} moves a {}-byte value through "
        "a ring of another size",
        file, error.line, error.value);
  }

  void supervise(Clock::time_point deadline) {
    bool autoruns = false;
    for (const Invocation& invocation : run_->invocations) autoruns |= invocation.autorun;
    std::optional<Snapshot> previous;
    Clock::time_point previous_at;
    for (;;) {
      check_failures();
      const bool finished = launches_finished();
      if (finished && !autoruns) {
        stop(stop_grace);  // nothing runs any more: returns at once
        return;
      }
      const auto now = Clock::now();
      if (const std::optional<Snapshot> s = settled()) {
        if (previous && *previous == *s) {
          if (now - previous_at >= settle_time) {
            // Every autorun kernel waits to read: the run's normal end.
            if (!s->launches_running && s->blocked_writes == 0) {
              stop(stop_grace);
              return;
            }
            if (s->launches_running) {
              const std::string message = "deadlock: every live kernel is blocked" +
                                          blocked_operations() + waiting_launches();
              stop(stop_grace);
              throw runtime::DeadlockError(message);
            }
          }
        } else {
          previous = s;
          previous_at = now;
        }
      } else {
        previous.reset();
      }
      if (now >= deadline) {
        std::vector<std::string> running;
        for (const Invocation& invocation : run_->invocations)
          if (!invocation.autorun && status_of(invocation) != CL_COMPLETE)
            running.push_back(invocation.name);
        std::string message = fmt::format("timeout: kernels still running after {} ms: {}",
                                          timeout_.count(), fmt::join(running, ", "));
        if (running.empty())
          message = fmt::format(
              "timeout: after {} ms the launches have finished but autorun {} still running "
              "(not waiting to read a channel, as an idle autorun kernel does)",
              timeout_.count(), fmt::join(busy_autoruns(), ", "));
        message += blocked_operations();
        stop(stop_grace);
        throw runtime::TimeoutError(message);
      }
      std::this_thread::sleep_for(poll_interval);
    }
  }

  // One line per launch that has not started: it waits for a blocked one.
  std::string waiting_launches() const {
    std::string text;
    for (const Invocation& invocation : run_->invocations) {
      if (invocation.autorun) continue;
      const cl_int status = status_of(invocation);
      if (status != CL_QUEUED && status != CL_SUBMITTED) continue;
      text += fmt::format(
          "\n  {} not started: launched after a wait for, or on the queue of, a "
          "blocked launch",
          invocation.name);
    }
    return text;
  }

  // The autorun kernels with a work-group that is not waiting to read a ring now.
  std::vector<std::string> busy_autoruns() const {
    std::map<std::string, int> reading;  // kernel -> work-groups waiting to read
    const PoclRings& rings = *run_->rings;
    for (size_t i = 0; i < rings.size(); ++i) {
      const PoclRingState state = rings.state(i);
      if (state.blocked_reads == 0) continue;
      if (const PoclChannelSite* site =
              facts_.site(unsigned(state.read_line), ring_channels_[i], true))
        reading[site->function] += state.blocked_reads;
    }
    std::vector<std::string> busy;
    for (const Invocation& invocation : run_->invocations)
      if (invocation.autorun && reading[invocation.kernel->name] < invocation.spinning)
        busy.push_back("kernel " + invocation.kernel->name);
    if (busy.empty())
      busy.push_back("kernels are");  // they moved on between the two looks
    else
      busy.back() += busy.size() == 1 ? " is" : " are";
    return busy;
  }

  // One line per ring operation waiting now.
  std::string blocked_operations() const {
    std::string text;
    const PoclRings& rings = *run_->rings;
    for (size_t i = 0; i < rings.size(); ++i) {
      const PoclRingState state = rings.state(i);
      auto line = [&](bool read, int count, int at) {
        const PoclChannelSite* site = facts_.site(unsigned(at), ring_channels_[i], read);
        const model::KernelInfo* kernel = site ? program().kernel(site->function) : nullptr;
        const bool autorun = kernel && kernel->autorun;
        std::string who = site ? site->function : std::string("a kernel");
        if (count > 1) who = fmt::format("{} work-groups of {}", count, who);
        const std::string where = site ? fmt::format("{}:{}", site->file, at)
                                       : fmt::format("{}:{}", source_.file.filename().string(), at);
        const bool full = !read && state.fill() == state.capacity;
        text +=
            fmt::format("\n  {}{} blocked on {} of channel {} ({}{}) at {}", who,
                        autorun ? " (autorun)" : "", read ? "read" : "write", rings.spec(i).name,
                        values(state.fill()), full ? ", the ring's capacity on pocl" : "", where);
      };
      if (state.blocked_reads > 0) line(true, state.blocked_reads, state.read_line);
      if (state.blocked_writes > 0) line(false, state.blocked_writes, state.write_line);
    }
    return text;
  }

  // Sets the stop flag and gives the kernels `grace` to return; those that do not are reported
  // and the run's OpenCL objects are left to them.
  void stop(Clock::duration grace) {
    stopped_ = true;
    run_->rings->stop();
    for (auto& [number, queue] : run_->queues) clFlush(queue.get());
    const auto until = Clock::now() + grace;
    std::vector<std::string> stuck;
    for (const Invocation& invocation : run_->invocations) {
      cl_int status;
      while ((status = status_of(invocation)) > CL_COMPLETE && Clock::now() < until)
        std::this_thread::sleep_for(poll_interval);
      if (status > CL_COMPLETE) stuck.push_back(invocation.name);
    }
    if (stuck.empty()) return;
    abandon_ = true;
    late_warnings_.push_back(fmt::format(
        "{} still running after the run stopped (a loop inside that never returns, as an "
        "autorun kernel's `while (1)` may be): PoCL keeps {} busy until the process exits",
        fmt::join(stuck, ", "), stuck.size() == 1 ? "its worker thread" : "their worker threads"));
  }

  model::SdkSource source_;
  model::SdkModule module_;
  PoclProgramFacts facts_;
  std::chrono::milliseconds timeout_;
  std::vector<HostStream> streams_;
  std::vector<Invocation> pending_;
  std::map<std::string, size_t> channel_rings_;  // channel -> its first element's ring
  std::map<std::string, size_t> pipe_rings_;     // host pipe -> its ring
  std::vector<std::string> ring_channels_;       // per ring: its channel's or pipe's name
  std::map<std::byte*, size_t> buffer_bytes_;
  std::vector<std::string> late_warnings_;
  std::unique_ptr<Run> run_;
  int phase_ = 0;  // barriers so far
  bool stopped_ = false;
  bool abandon_ = false;
  int queue_count_ = 0;
};

}  // namespace

std::unique_ptr<KernelBackend> make_sdk_pocl_backend(const model::SdkSource& source,
                                                     std::chrono::milliseconds timeout) {
  return std::make_unique<SdkPoclBackend>(source, timeout);
}

}  // namespace threefold
