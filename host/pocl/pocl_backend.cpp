#include "pocl/pocl_backend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <set>
#include <stdexcept>

#include "pocl/opencl_device.hpp"
#include "support/content_hash.hpp"
#include "support/source_paths.hpp"
#include "support/text_file.hpp"

namespace threefold {
namespace {

constexpr int max_channels = 4;   // channel regions in the channel buffer (hls.h numbers them)
constexpr int32_t end_mark = -1;  // the portability protocol's END_MARK: a stream's last value

// The program text by #include, headed by a hash of every file involved, because PoCL's cache
// keys on the text it is given. The host's pipe ends come last, with what they need.
std::string program_source(const PortableProgram& program) {
  const auto root = threefold_source_dir();
  uint64_t hash = content_hash(read_text_file(root / "host" / "pocl" / "host_pipe_endpoints.cl"));
  if (program.file.is_absolute()) hash = content_hash(read_text_file(program.file), hash);
  return fmt::format(
      "/* threefold sources {:016x} */\n#include \"{}\"\n#include \"hls/hls.h\"\n#ifndef END_MARK\n"
      "#define END_MARK ({})\n#endif\n#include \"pocl/host_pipe_endpoints.cl\"\n",
      kernel_sources_hash(hash), program.file.string(), end_mark);
}

// A define's integer value; `fallback` when it is absent or not a plain number.
int64_t define_int(const std::map<std::string, std::string>& defines, const std::string& name,
                   int64_t fallback) {
  const auto found = defines.find(name);
  if (found == defines.end()) return fallback;
  int64_t value = 0;
  const char* end = found->second.data() + found->second.size();
  const auto [at, error] = std::from_chars(found->second.data(), end, value);
  return error == std::errc() && at == end ? value : fallback;
}

std::vector<std::byte> handle_bytes(cl_mem memory) {
  std::vector<std::byte> bytes(sizeof memory);
  std::memcpy(bytes.data(), &memory, sizeof memory);
  return bytes;
}

struct Param {
  std::string name;
  cl_kernel_arg_address_qualifier address;  // private: a value; global, constant: a buffer
  bool pipe = false;                        // an OpenCL pipe (the SDK's host pipes)
};

// Host pipe X at parameter i: hls.h expands HOST_PIPE_IN/OUT to X_slots, X_ctl, X_capacity.
std::string host_pipe_at(const std::vector<Param>& params, size_t i) {
  const std::string& first = params[i].name;
  if (i + 2 >= params.size() || first.size() <= 6 || !first.ends_with("_slots")) return {};
  std::string name = first.substr(0, first.size() - 6);
  const bool pipe = params[i + 1].name == name + "_ctl" && params[i + 2].name == name + "_capacity";
  return pipe ? name : "";
}

class PoclBackend final : public KernelBackend {
 public:
  PoclBackend(const PortableProgram& program, PoclMode mode)
      : device_(OpenClDevice::instance()), program_(program), mode_(mode) {}

  void bind_stream(const HostStream& stream) override {
    if (object_)  // the bound pipes decide concurrency, hence the program's ring defines
      throw std::logic_error(fmt::format("pocl: host pipe {} bound after a launch", stream.name));
    if (sdk_host_pipes()) {  // the platform's own host pipes carry any value size
      Stream& s = streams_[stream.name] = Stream();
      s.stream = stream;
      s.pending = stream.input;
      s.sdk_pipe = device_.make_host_pipe(stream.host_writes, size_t(stream.value_bytes),
                                          int(define_int(program_.defines, "HOST_PIPE_DEPTH", 64)));
      return;
    }
    if (stream.value_bytes != 16)
      throw std::invalid_argument(fmt::format(
          "pocl: host pipe {} has {}-byte values; the PoCL pipe ends carry int4 (16 bytes)",
          stream.name, stream.value_bytes));
    Stream& s = streams_[stream.name] = Stream();
    s.stream = stream;
    s.pending = stream.input;
  }

  void launch(const KernelLaunch& launch) override {
    const size_t transfers = transfers_.size();
    try {
      add_launch(launch);
    } catch (...) {  // a refused launch must not copy back into memory its host may free
      transfers_.resize(transfers);
      throw;
    }
  }

  void finish() override { run_pending(); }

  void write_stream_value(const std::string& name, std::span<const std::byte> value) override {
    Stream& s = stream(name);
    if (!s.stream.host_writes || value.size() != size_t(s.stream.value_bytes))
      throw std::invalid_argument(fmt::format(
          "pocl: host pipe {} takes no {}-byte value from the host", name, value.size()));
    s.pending.insert(s.pending.end(), value.begin(), value.end());
  }

  StreamValue read_stream_value(const std::string& name) override {
    Stream& s = stream(name);
    if (s.stream.host_writes)
      throw std::invalid_argument(fmt::format("pocl: host pipe {} is not read by the host", name));
    const auto n = size_t(s.stream.value_bytes);
    if (s.read_at + n > s.drained.size()) run_pending();
    if (s.read_at + n > s.drained.size())
      throw std::runtime_error(
          fmt::format("pocl: host pipe {} is empty and every launched kernel has ended", name));
    const std::byte* at = s.drained.data() + s.read_at;
    s.read_at += n;
    return {{at, at + n}, 0};
  }

  BackendResult wait() override {
    finish();
    BackendResult result;
    for (const auto& [name, s] : streams_)
      if (!s.stream.host_writes) result.stream_outputs[name] = s.drained;
    return result;
  }

  std::string execution_mode() const override {
    if (sdk_host_pipes() && !streams_.empty())
      return fmt::format("{}, its own host pipes (cl_intel_fpga_host_pipe)", device_.name());
    if (needed() == 1) return fmt::format("PoCL on {}, one kernel per invocation", device_.name());
    if (concurrent())
      return fmt::format(
          "PoCL on {}, {} kernels concurrently on {} queues (rings of the declared depth)",
          device_.name(), needed(), needed());
    return fmt::format(
        "PoCL on {}, SEQUENTIAL FALLBACK ({} worker threads < {} kernels): rings "
        "sized for a whole invocation, declared depths not exercised",
        device_.name(), device_.compute_units(), needed());
  }

 private:
  struct Kernel {
    ClKernel object;
    std::vector<Param> params;
  };
  struct Setting {
    cl_uint index;
    std::vector<std::byte> bytes;  // a value or a cl_mem handle; empty: a __local size
    size_t local;
    std::string pipe;  // a host pipe: its ring's slots, ctl and capacity (three parameters)
  };
  struct Pending {
    const Kernel* kernel;
    std::optional<runtime::NdRange> range;
    cl_command_queue queue;
    std::vector<Setting> settings;
  };
  struct Transfer {  // host memory a kernel sees, copied in at launch and back at finish
    std::span<std::byte> host;
    ClBuffer memory;
    KernelArg::Direction direction = KernelArg::Direction::both;
  };
  struct Stream {
    HostStream stream;
    std::vector<std::byte> pending;  // written by the host, not fed yet
    std::vector<std::byte> drained;  // read from the device
    size_t read_at = 0;
    size_t written = 0;             // the platform's host pipe: bytes of `pending` written so far
    ClBuffer slots, ctl, endpoint;  // a run's ring; the feeder's or drain's buffer
    int capacity = 0;
    uint64_t values = 0;
    ClBuffer sdk_pipe;   // the platform's host pipe, where it has them
    bool ended = false;  // a drain of the platform's pipe has read the end packet
  };

  // A platform with the SDK's host pipe functions builds the kernels' host pipes as such: no
  // ring emulation, no feeder or drain kernels (host_pipe_endpoints.cl).
  bool sdk_host_pipes() const { return device_.read_host_pipe() != nullptr; }

  void add_launch(const KernelLaunch& launch) {
    build();
    const Kernel& kernel = kernel_named(launch.kernel);
    Pending pending{&kernel, launch.range, queue(concurrent() ? launch.queue : 0), {}};
    const auto mismatch = [&](size_t i, const std::string& why) {
      return std::invalid_argument(fmt::format("pocl: kernel {} parameter {} ({}): {}",
                                               launch.kernel, i, kernel.params[i].name, why));
    };
    size_t next = 0;
    for (size_t i = 0; i < kernel.params.size(); ++i) {
      const Param& param = kernel.params[i];
      Setting setting{
          cl_uint(i),
          {},
          0,
          sdk_host_pipes() ? (param.pipe ? param.name : "") : host_pipe_at(kernel.params, i)};
      if (param.name == "tf_channels") {
        setting.bytes = handle_bytes(channels());
        pending.settings.push_back(std::move(setting));
        continue;
      }
      using Kind = KernelArg::Kind;
      const Kind wanted = !setting.pipe.empty()                            ? Kind::host_pipe
                          : param.address == CL_KERNEL_ARG_ADDRESS_PRIVATE ? Kind::value
                          : param.address == CL_KERNEL_ARG_ADDRESS_LOCAL   ? Kind::local_bytes
                                                                           : Kind::buffer;
      if (next == launch.args.size()) throw mismatch(i, "the launch has no argument left for it");
      const KernelArg& arg = launch.args[next++];
      const auto label = [](Kind kind, const std::string& name) {
        constexpr const char* kinds[] = {"buffer", "value", "__local size", "host pipe"};
        return fmt::format("{}{}{}", kinds[int(kind)], name.empty() ? "" : " ", name);
      };
      if (arg.kind != wanted || (wanted == Kind::host_pipe && arg.name != setting.pipe))
        throw mismatch(i, fmt::format("takes a {}, not a {}", label(wanted, setting.pipe),
                                      label(arg.kind, arg.name)));
      if (wanted == Kind::host_pipe) {
        stream(setting.pipe);  // bound?
        if (!sdk_host_pipes()) i += 2;
      } else if (wanted == Kind::buffer) {
        setting.bytes = handle_bytes(device_buffer(arg, pending.queue));
      } else if (wanted == Kind::value) {
        setting.bytes = arg.value;
        // Checked now, set again at enqueue: the error belongs to this launch.
        if (apply(kernel.object.get(), setting) != CL_SUCCESS)
          throw mismatch(i, fmt::format("a {}-byte value does not fit it", arg.value.size()));
      } else {
        setting.local = size_t(arg.local_bytes);
      }
      pending.settings.push_back(std::move(setting));
    }
    if (next != launch.args.size())
      throw std::invalid_argument(
          fmt::format("pocl: kernel {} takes {} arguments, the launch gives {}", launch.kernel,
                      next, launch.args.size()));
    pending_.push_back(std::move(pending));
  }

  // Kernels that must run at once: the program's, and each host pipe's feeder or drain.
  int needed() const { return program_.concurrent_kernels + int(streams_.size()); }
  bool concurrent() const {
    return needed() > 1 && (mode_ == PoclMode::concurrent ||
                            (mode_ == PoclMode::automatic && device_.compute_units() >= needed()));
  }

  void build() {
    if (object_) return;
    auto defines = program_.defines;
    if (concurrent()) {
      defines.try_emplace("TF_REGION_SLOTS",
                          std::to_string(std::max<uint64_t>(program_.largest_channel_depth, 1024)));
    } else if (needed() > 1 && program_.concurrent_kernels > 1) {
      if (program_.values_per_invocation == 0)
        throw std::invalid_argument(fmt::format(
            "pocl: {} gives no values_per_invocation to size the sequential fallback's channels",
            program_.file.string()));
      defines.try_emplace("TF_RING_SLOTS", std::to_string(program_.values_per_invocation));
    }
    std::string options = fmt::format("-cl-std=CL2.0 -cl-kernel-arg-info -I{} -I{}",
                                      (threefold_source_dir() / "kernels").string(),
                                      (threefold_source_dir() / "host").string());
    for (const auto& [name, value] : defines) options += fmt::format(" -D{}={}", name, value);
    region_slots_ =
        define_int(defines, "TF_RING_SLOTS", define_int(defines, "TF_REGION_SLOTS", 1024));
    object_ = device_.program(program_source(program_), options);
  }

  const Kernel& kernel_named(const std::string& name) {
    if (const auto found = kernels_.find(name); found != kernels_.end()) return found->second;
    cl_int status;
    Kernel kernel{ClKernel(clCreateKernel(object_, name.c_str(), &status)), {}};
    if (status != CL_SUCCESS)
      throw OpenClError("clCreateKernel", status,
                        fmt::format("kernel {} of {}", name, program_.file.string()));
    const cl_kernel k = kernel.object.get();
    cl_uint count = 0;
    cl_check(clGetKernelInfo(k, CL_KERNEL_NUM_ARGS, sizeof count, &count, nullptr),
             "clGetKernelInfo");
    for (cl_uint i = 0; i < count; ++i) {
      char text[256] = {};
      cl_kernel_arg_address_qualifier address = 0;
      cl_kernel_arg_type_qualifier type = 0;
      cl_check(clGetKernelArgInfo(k, i, CL_KERNEL_ARG_NAME, sizeof text - 1, text, nullptr),
               "clGetKernelArgInfo");
      cl_check(clGetKernelArgInfo(k, i, CL_KERNEL_ARG_ADDRESS_QUALIFIER, sizeof address, &address,
                                  nullptr),
               "clGetKernelArgInfo");
      cl_check(clGetKernelArgInfo(k, i, CL_KERNEL_ARG_TYPE_QUALIFIER, sizeof type, &type, nullptr),
               "clGetKernelArgInfo");
      kernel.params.push_back({text, address, (type & CL_KERNEL_ARG_TYPE_PIPE) != 0});
    }
    return kernels_.emplace(name, std::move(kernel)).first->second;
  }

  cl_command_queue queue(int index) {  // in order, created on demand; negative: the pipe ends'
    auto [at, fresh] = queues_.try_emplace(index);
    if (fresh) at->second = device_.make_queue();
    return at->second.get();
  }
  void copy(cl_mem to, const void* from, size_t bytes, cl_command_queue q) {
    if (bytes > 0)
      cl_check(clEnqueueWriteBuffer(q, to, CL_TRUE, 0, bytes, from, 0, nullptr, nullptr),
               "clEnqueueWriteBuffer");
  }
  void copy(void* to, cl_mem from, size_t bytes) {
    if (bytes > 0)
      cl_check(clEnqueueReadBuffer(queue(0), from, CL_TRUE, 0, bytes, to, 0, nullptr, nullptr),
               "clEnqueueReadBuffer");
  }
  ClBuffer zeroed(size_t bytes) {
    ClBuffer buffer = device_.make_buffer(bytes);
    copy(buffer.get(), std::vector<std::byte>(bytes).data(), bytes, queue(0));
    return buffer;
  }
  // One buffer for all channels, kept across runs: ring counters carry over like channel state.
  cl_mem channels() {
    if (!channels_.get())
      channels_ = zeroed(size_t(max_channels) * size_t(4 + 4 * region_slots_) * sizeof(int32_t));
    return channels_.get();
  }
  // One device buffer per host buffer per run, so kernels sharing it see each other's writes.
  cl_mem device_buffer(const KernelArg& arg, cl_command_queue q) {
    for (const Transfer& t : transfers_)
      if (t.host.data() == arg.buffer.data() && t.host.size() == arg.buffer.size())
        return t.memory.get();
    transfers_.push_back({arg.buffer, device_.make_buffer(arg.buffer.size()), arg.direction});
    if (arg.direction != KernelArg::Direction::from_device)
      copy(transfers_.back().memory.get(), arg.buffer.data(), arg.buffer.size(), q);
    return transfers_.back().memory.get();
  }
  Stream& stream(const std::string& name) {
    const auto found = streams_.find(name);
    if (found == streams_.end())
      throw std::invalid_argument(fmt::format("pocl: host pipe {} was not bound", name));
    return found->second;
  }

  cl_int apply(cl_kernel kernel, const Setting& s) {
    if (s.pipe.empty())
      return clSetKernelArg(kernel, s.index, s.bytes.empty() ? s.local : s.bytes.size(),
                            s.bytes.empty() ? nullptr : s.bytes.data());
    const Stream& p = streams_.at(s.pipe);
    if (sdk_host_pipes()) {
      const cl_mem pipe = p.sdk_pipe.get();
      return clSetKernelArg(kernel, s.index, sizeof pipe, &pipe);
    }
    const cl_mem slots = p.slots.get(), ctl = p.ctl.get();
    cl_int status = clSetKernelArg(kernel, s.index, sizeof slots, &slots);
    if (status == CL_SUCCESS) status = clSetKernelArg(kernel, s.index + 1, sizeof ctl, &ctl);
    if (status == CL_SUCCESS)
      status = clSetKernelArg(kernel, s.index + 2, sizeof p.capacity, &p.capacity);
    return status;
  }
  void enqueue(cl_command_queue q, cl_kernel kernel, const std::optional<runtime::NdRange>& range) {
    if (!range) {
      enqueue_task(q, kernel);
    } else {
      size_t offset[3], global[3], local[3];
      for (int d = 0; d < 3; ++d) {
        offset[d] = size_t(range->global_offset[d]);
        global[d] = size_t(range->global_size[d]);
        local[d] = size_t(range->local_size[d]);
      }
      cl_check(clEnqueueNDRangeKernel(q, kernel, range->dimensions, offset, global, local, 0,
                                      nullptr, nullptr),
               "clEnqueueNDRangeKernel");
    }
    // Sequential: each kernel ends before the next starts, so rings must hold a whole run.
    if (!concurrent() && !sdk_host_pipes()) cl_check(clFinish(q), "clFinish");
  }

  // The deferred launches, now that the host's values are known: feeders, kernels, drains.
  void run_pending() {
    if (pending_.empty()) return;
    if (sdk_host_pipes()) return run_pending_with_host_pipes();
    std::set<std::string> used;
    for (const Pending& p : pending_)
      for (const Setting& s : p.settings)
        if (!s.pipe.empty()) used.insert(s.pipe);
    uint64_t written = 0;
    for (const auto& name : used)
      if (const Stream& s = streams_.at(name); s.stream.host_writes)
        written += s.pending.size() / size_t(s.stream.value_bytes);
    // A drain's buffer holds a whole run: one value per value written, plus the program's own.
    const uint64_t invocation = std::max<uint64_t>(written + program_.values_per_invocation, 1);
    const auto depth = int(define_int(program_.defines, "HOST_PIPE_DEPTH", 64));
    for (const auto& name : used) {
      Stream& s = streams_.at(name);
      const auto bytes = size_t(s.stream.value_bytes);
      s.values =
          s.stream.host_writes ? s.pending.size() / bytes : std::max(s.stream.count, invocation);
      s.capacity = concurrent() ? depth : int(std::max<uint64_t>(s.values, 1));
      s.slots = device_.make_buffer(size_t(s.capacity) * bytes);
      s.ctl = zeroed(2 * sizeof(int32_t));
      s.endpoint = device_.make_buffer(size_t(s.values) * bytes);
      copy(s.endpoint.get(), s.pending.data(), s.pending.size(), queue(0));
      s.pending.clear();
    }
    int ends = 0;  // concurrent: each pipe end on a queue of its own, so ring depths are real
    const auto run_ends = [&](bool feeders) {
      for (const auto& name : used) {
        Stream& s = streams_.at(name);
        if (s.stream.host_writes != feeders) continue;
        const cl_kernel k =
            kernel_named(feeders ? "tf_host_pipe_feeder" : "tf_host_pipe_drain").object.get();
        if (feeders)
          set_kernel_args(k, s.endpoint.get(), int(s.values), s.slots.get(), s.ctl.get(),
                          s.capacity);
        else
          set_kernel_args(k, s.endpoint.get(), s.slots.get(), s.ctl.get(), s.capacity);
        enqueue(queue(concurrent() ? -1 - ends++ : 0), k, std::nullopt);
      }
    };
    run_ends(true);
    for (const Pending& p : pending_) {
      for (const Setting& s : p.settings)
        cl_check(apply(p.kernel->object.get(), s), "clSetKernelArg");
      enqueue(p.queue, p.kernel->object.get(), p.range);
    }
    pending_.clear();
    run_ends(false);
    for (const auto& [index, q] : queues_) cl_check(clFlush(q.get()), "clFlush");
    for (const auto& [index, q] : queues_) cl_check(clFinish(q.get()), "clFinish");
    for (const Transfer& t : transfers_)
      if (t.direction != KernelArg::Direction::to_device)
        copy(t.host.data(), t.memory.get(), t.host.size());
    transfers_.clear();
    for (const auto& name : used) collect_drained(streams_.at(name));
  }
  // The launches, then the host's side of their host pipes as an SDK host program does it: it
  // writes while a pipe takes values and reads whatever has come back when it does not, until
  // every value is written and every drain has read its end packet.
  void run_pending_with_host_pipes() {
    std::set<std::string> used;  // the pipes of these launches (a drain ends at its end packet)
    for (const Pending& p : pending_)
      for (const Setting& s : p.settings)
        if (!s.pipe.empty()) used.insert(s.pipe), streams_.at(s.pipe).ended = false;
    for (const Pending& p : pending_) {
      for (const Setting& s : p.settings)
        cl_check(apply(p.kernel->object.get(), s), "clSetKernelArg");
      enqueue(p.queue, p.kernel->object.get(), p.range);
    }
    pending_.clear();
    for (const auto& [index, q] : queues_) cl_check(clFlush(q.get()), "clFlush");
    const auto write = device_.write_host_pipe();
    const auto read = device_.read_host_pipe();
    for (bool more = true; more;) {
      more = false;
      for (auto& [name, s] : streams_) {
        if (!used.count(name)) continue;
        const auto bytes = size_t(s.stream.value_bytes);
        if (s.stream.host_writes) {
          while (s.written + bytes <= s.pending.size()) {
            const cl_int status = write(s.sdk_pipe.get(), s.pending.data() + s.written);
            if (status == host_pipe_full) break;
            cl_check(status, "clWritePipeIntelFPGA");
            s.written += bytes;
          }
          if (s.written + bytes <= s.pending.size()) more = true;
        } else if (!s.ended) {
          std::vector<std::byte> value(bytes);
          const cl_int status = read(s.sdk_pipe.get(), value.data());
          if (status != host_pipe_empty) {
            cl_check(status, "clReadPipeIntelFPGA");
            s.drained.insert(s.drained.end(), value.begin(), value.end());
            int32_t first = 0;
            std::memcpy(&first, value.data(), std::min(sizeof first, bytes));
            s.ended = bytes >= sizeof first && first == end_mark;
          }
          if (!s.ended) more = true;
        }
      }
    }
    for (auto& [name, s] : streams_)
      if (s.stream.host_writes) s.pending.clear(), s.written = 0;
    for (const auto& [index, q] : queues_) cl_check(clFinish(q.get()), "clFinish");
    for (const Transfer& t : transfers_)
      if (t.direction != KernelArg::Direction::to_device)
        copy(t.host.data(), t.memory.get(), t.host.size());
    transfers_.clear();
  }

  // The drain stops after the first value whose first int is END_MARK (the portability
  // protocol's end packet); it has no bound on its buffer, hence the whole-run size above.
  void collect_drained(Stream& s) {
    s.slots = {}, s.ctl = {};
    if (s.stream.host_writes) return;
    const auto bytes = size_t(s.stream.value_bytes);
    std::vector<std::byte> out(size_t(s.values) * bytes);
    copy(out.data(), s.endpoint.get(), out.size());
    for (size_t at = 0; at < out.size(); at += bytes) {
      s.drained.insert(s.drained.end(), out.data() + at, out.data() + at + bytes);
      int32_t first;
      std::memcpy(&first, out.data() + at, sizeof first);
      if (first == end_mark) return;
    }
    throw std::runtime_error(
        fmt::format("pocl: host pipe {} ended without the end packet", s.stream.name));
  }

  OpenClDevice& device_;
  PortableProgram program_;
  PoclMode mode_;
  cl_program object_ = nullptr;  // built at the first launch, once the host pipes are bound
  int64_t region_slots_ = 1024;
  std::map<int, ClQueue> queues_;
  std::map<std::string, Kernel> kernels_;
  ClBuffer channels_;
  std::map<std::string, Stream> streams_;
  std::vector<Pending> pending_;
  std::vector<Transfer> transfers_;
};

}  // namespace

std::unique_ptr<KernelBackend> make_pocl_backend(const PortableProgram& program, PoclMode mode) {
  return std::make_unique<PoclBackend>(program, mode);
}

}  // namespace threefold
