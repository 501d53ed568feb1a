#include "golden/sdk_golden_backend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <set>
#include <stdexcept>

#include "backends/kernel_arguments.hpp"
#include "backends/unread_channels.hpp"
#include "native/sdk_native_build.hpp"
#include "runtime/bounds_check.hpp"
#include "runtime/thread_runtime.hpp"

namespace threefold {
namespace {

thread_local int current_compute_unit[3] = {0, 0, 0};

unsigned long answer_work_item(int query, unsigned dimension) {
  if (query == model::compute_id_query) return dimension < 3 ? current_compute_unit[dimension] : 0;
  return tf_rt_work_item(query, dimension);
}

// One invocation of a kernel function (one compute unit of a launch).
struct PreparedLaunch {
  const model::SdkEntry* entry = nullptr;
  std::string name;  // for reports: "consumer" or "consumer[2]"
  int compute_id[3] = {0, 0, 0};
  std::unique_ptr<NativeArguments> args;
  std::optional<runtime::NdRange> range;
  // NDRange: this invocation's share of the work-groups (a compute unit's), and for golden,
  // whose one invocation runs every unit's share, the kernel whose compute id each group gets.
  uint64_t first_group = 0, group_stride = 1;
  const model::KernelInfo* compute_ids_of = nullptr;
};

class SdkThreadBackend final : public KernelBackend, private LiveHostPipes {
 public:
  SdkThreadBackend(std::shared_ptr<const model::SdkNative> native,
                   std::chrono::milliseconds timeout)
      : native_(std::move(native)), ir_(native_->build == model::SdkBuild::ir), timeout_(timeout) {
    native_->bind(tf_rt_channel, answer_work_item, tf_rt_barrier);
    native_->bind_checks(tf_rt_bounds_check, tf_rt_division_check);
    runtime::clear_buffers();
    std::vector<runtime::AccessSite> access_sites;
    for (const model::SdkAccessSite& s : native_->access_sites)
      access_sites.push_back({s.function, s.parameter, s.location, s.store, s.helper});
    runtime::set_access_sites(std::move(access_sites));
    for (const model::ChannelInfo& c : native_->program.channels) {
      auto* base = static_cast<std::byte*>(native_->channel_address(c.name));
      for (uint64_t i = 0; i < c.elements(); ++i)
        runtime_.declare_channel(base + i * c.payload_bytes, c.element_name(i),
                                 int(c.payload_bytes));
    }
    std::vector<runtime::Site> sites;
    for (const model::RuntimeSite& s : native_->sites)
      sites.push_back({s.location, s.operation, s.channel, display_name(s.function)});
    runtime_.set_sites(std::move(sites));
  }

  std::string execution_mode() const override {
    return ir_ ? "HLS-transformed IR, native, kernels as threads"
               : "front-end IR without HLS transforms, native, kernels as threads";
  }

  void bind_stream(const HostStream& stream) override {
    void* address = stream_address(stream.name, stream.value_bytes);
    if (stream.live) {
      live_[stream.name] = {address, stream.value_bytes};
      if (!stream.host_writes) live_reads_.push_back(stream);
    } else if (stream.host_writes) {
      std::vector<std::byte> value(size_t(stream.value_bytes));
      for (size_t at = 0; at + size_t(stream.value_bytes) <= stream.input.size();
           at += size_t(stream.value_bytes)) {
        std::memcpy(value.data(), stream.input.data() + at, value.size());
        runtime_.channel(int(runtime::ChannelOpCode::write), address, value.data(),
                         stream.value_bytes, -1);
      }
    } else {
      drains_.push_back(stream);
    }
  }

  void launch(const KernelLaunch& launch) override {
    for (const KernelArg& arg : launch.args)
      if (arg.kind == KernelArg::Kind::buffer)
        runtime::register_buffer(arg.buffer.data(), arg.buffer.size(), arg.name, arg.element_bytes);
    const auto entries = native_->entries_of(launch.kernel);
    const model::KernelInfo* kernel = native_->program.kernel(launch.kernel);
    if (entries.empty() || !kernel) throw std::invalid_argument("no kernel " + launch.kernel);
    launched_.insert(launch.kernel);
    // A single-work-item launch starts every compute unit; golden gives each its id at run time.
    const int units = !launch.range && !ir_ ? kernel->total_compute_units() : 1;
    std::vector<std::unique_ptr<PreparedLaunch>> invocations;
    for (int unit = 0; unit < int(entries.size()) * units; ++unit) {
      const model::SdkEntry* entry = entries[size_t(unit / units)];
      auto prepared = std::make_unique<PreparedLaunch>();
      prepared->entry = entry;
      prepared->name =
          units > 1 ? fmt::format("{}[{}]", launch.kernel, unit) : display_name(entry->function);
      set_compute_id(*kernel, units > 1 ? unit : 0, prepared->compute_id);
      prepared->range = launch.range;
      // Work-group g runs on compute unit g mod N, on every build (the model and ir run each
      // unit's copy on its share; golden's one invocation gives each group that unit's id).
      if (launch.range && entries.size() > 1) {
        prepared->first_group = uint64_t(unit);
        prepared->group_stride = entries.size();
      } else if (launch.range && kernel->total_compute_units() > 1) {
        prepared->compute_ids_of = kernel;
      }
      prepared->args = std::make_unique<NativeArguments>(
          launch.args, [this](const std::string& pipe) { return stream_address(pipe, 0); });
      invocations.push_back(std::move(prepared));
    }
    phases_.back()[launch.queue].push_back(std::move(invocations));
  }

  void barrier() override { phases_.emplace_back(); }

  // The kernels start now, on the host's thread, so that the host's first call finds them
  // running; wait() then only waits. Channels here have no bound: a write always goes.
  LiveHostPipes* live_host_pipes() override {
    if (live_.empty()) return nullptr;
    if (!started_) {
      if (phases_.size() > 1)
        throw std::logic_error("live host pipes with launches behind a barrier");
      runtime_.attach_host();
      start_autorun_kernels();
      start_launches(phases_.back());
      started_ = true;
    }
    return this;
  }

  BackendResult wait() override {
    if (!started_) start_autorun_kernels();
    // The launches between two barriers run together; the host waits for them (the autorun
    // kernels keep waiting on their channels) before the next ones start.
    // One --timeout for the whole run, as pocl counts it.
    const auto deadline = std::chrono::steady_clock::now() + timeout_;
    const auto time_left = [&] {
      return std::max(std::chrono::milliseconds(0),
                      std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now()));
    };
    for (size_t phase = 0; !started_ && phase + 1 < phases_.size(); ++phase) {
      start_launches(phases_[phase]);
      runtime_.settle(time_left());
    }
    if (!started_) start_launches(phases_.back());
    runtime_.wait(time_left());
    BackendResult result;
    // A live pipe's values the host has not read yet are the run's output.
    for (HostStream drain : live_reads_) {
      drain.count = UINT64_MAX;
      drains_.push_back(drain);
    }
    for (const HostStream& drain : drains_) {
      void* address = stream_address(drain.name, drain.value_bytes);
      std::vector<std::byte>& out = result.stream_outputs[drain.name];
      std::vector<std::byte> value(size_t(drain.value_bytes));
      for (uint64_t n = 0; n < drain.count; ++n) {
        if (!runtime_.channel(int(runtime::ChannelOpCode::read_nb), address, value.data(),
                              drain.value_bytes, -1))
          break;
        out.insert(out.end(), value.begin(), value.end());
      }
    }
    refuse_fills_beyond_depth();
    result.warnings = runtime_.leftover_warnings();
    result.channel_max_fill = runtime_.channel_max_fill();
    return result;
  }

 private:
  using Entry = void(void**);

  // Channels here have no bound (backends/unread_channels.hpp).
  void refuse_fills_beyond_depth() const {
    std::vector<UnreadChannel> left;
    for (const runtime::ThreadRuntime::Leftover& l : runtime_.leftovers()) {
      const std::optional<int> depth = declared_depth(native_->program, l.channel);
      if (!depth) continue;
      std::vector<ChannelEnd> ends;
      for (const model::RuntimeSite& site : native_->sites)
        if (site.channel == l.channel)
          ends.push_back({display_name(site.function), site.location,
                          site.operation.find("read") != std::string::npos,
                          launched_.count(site.function) > 0});
      left.push_back(unread_channel(l.channel, *depth, l.values, ends));
    }
    if (const auto beyond = beyond_depth(std::move(left)); !beyond.empty())
      throw runtime::DeadlockError(board_deadlock_report(beyond, "here channels have no bound"));
  }

  // Per queue, its launches in order, each as its invocations (one per compute unit).
  using Queues = std::map<int, std::vector<std::vector<std::unique_ptr<PreparedLaunch>>>>;

  // A queue with one launch: each of its compute units on a thread of its own (they may talk
  // through channels). A queue of several launches runs them in order on one thread.
  void start_launches(Queues& queues) {
    for (auto& [queue, launches] : queues) {
      if (launches.size() == 1) {
        for (const auto& l : launches.front())
          runtime_.launch(l->name, [this, l = l.get()] { run(*l); });
        continue;
      }
      std::vector<std::string> names;
      for (const auto& invocations : launches) {
        if (invocations.size() > 1)
          throw std::invalid_argument(fmt::format(
              "queue {}: a launch of {} compute units among other launches on the same queue "
              "(not supported yet: give it a queue of its own)",
              queue, invocations.size()));
        names.push_back(invocations.front()->name);
      }
      runtime_.launch(fmt::format("{}", fmt::join(names, ", ")), [this, &launches = launches] {
        for (const auto& invocations : launches) run(*invocations.front());
      });
    }
  }

  static std::string display_name(const std::string& function) {
    const size_t dot = function.rfind(".cu");
    return dot == std::string::npos
               ? function
               : fmt::format("{}[{}]", function.substr(0, dot), function.substr(dot + 3));
  }

  static void set_compute_id(const model::KernelInfo& kernel, int unit, int* id) {
    id[0] = unit % kernel.compute_units[0];
    id[1] = (unit / kernel.compute_units[0]) % kernel.compute_units[1];
    id[2] = unit / (kernel.compute_units[0] * kernel.compute_units[1]);
  }

  void run(PreparedLaunch& l) {
    std::copy(l.compute_id, l.compute_id + 3, current_compute_unit);
    auto* entry = native_->object->function<Entry>(l.entry->launch_symbol.c_str());
    void** args = l.args->pointers();
    if (l.range) {
      runtime::WorkItemOptions options{
          native_->uses_barriers, 256 * 1024, l.first_group, l.group_stride, {}};
      if (const model::KernelInfo* k = l.compute_ids_of)
        options.on_group = [k](uint64_t group) {
          set_compute_id(*k, int(group % uint64_t(k->total_compute_units())), current_compute_unit);
        };
      runtime::run_work_items(*l.range, options, [&] { entry(args); });
    } else
      runtime::run_single_work_item([&] { entry(args); });
  }

  // Golden runs one autorun thread per compute unit, with its compute id at run time; ir has
  // one copy per compute unit with the id folded in.
  void start_autorun(const model::KernelInfo& kernel) {
    for (const model::SdkEntry* e : native_->entries_of(kernel.name)) {
      auto* fn = native_->object->function<Entry>(e->launch_symbol.c_str());
      const int units = ir_ ? 1 : kernel.total_compute_units();
      for (int unit = 0; unit < units; ++unit) {
        int id[3];
        set_compute_id(kernel, unit, id);
        const std::string name =
            units > 1 ? fmt::format("{}[{}]", kernel.name, unit) : display_name(e->function);
        runtime_.launch_autorun(name, [fn, id0 = id[0], id1 = id[1], id2 = id[2]] {
          current_compute_unit[0] = id0;
          current_compute_unit[1] = id1;
          current_compute_unit[2] = id2;
          runtime::run_single_work_item([fn] { fn(nullptr); });
        });
      }
    }
  }

  void* stream_address(const std::string& name, int value_bytes) {
    for (const model::ChannelInfo& c : native_->program.channels)
      if (c.io == name) return native_->channel_address(c.name);
    auto& token = pipe_tokens_[name];
    if (!token) {
      token = std::make_unique<int64_t>(0);
      if (value_bytes <= 0) value_bytes = pipe_bytes(name);
      runtime_.declare_channel(token.get(), name, value_bytes);
    }
    return token.get();
  }

  int pipe_bytes(const std::string& name) const {
    for (const model::KernelInfo& k : native_->program.kernels)
      for (const model::KernelParam& p : k.params)
        if (p.name == name && p.kind == model::KernelParam::Kind::pipe) return int(p.pointee_bytes);
    return 4;
  }

  Call write(const std::string& pipe, std::span<const std::byte> value) override {
    const LivePipe& p = live_pipe(pipe, value.size());
    runtime_.channel(int(runtime::ChannelOpCode::write), p.address,
                     const_cast<std::byte*>(value.data()), p.value_bytes, -1);
    return Call::done;
  }
  Call read(const std::string& pipe, std::span<std::byte> value) override {
    const LivePipe& p = live_pipe(pipe, value.size());
    // Kernels that poll a channel never wait: a read gives up on them after a while.
    const int got = runtime_.host_read(p.address, value.data(), p.value_bytes,
                                       std::chrono::milliseconds(10));
    return got == 1 ? Call::done : got == 0 ? Call::stuck : Call::waited;
  }
  void detach() override { runtime_.detach_host(); }
  void give_up(const std::string& pipe, bool write) override {
    runtime_.give_up(fmt::format("{} of host pipe {}", write ? "write" : "read", pipe));
  }

  struct LivePipe {
    void* address = nullptr;
    int value_bytes = 0;
  };
  const LivePipe& live_pipe(const std::string& name, size_t bytes) const {
    const auto found = live_.find(name);
    if (found == live_.end() || size_t(found->second.value_bytes) != bytes)
      throw std::invalid_argument(
          fmt::format("golden: no live host pipe {} of {}-byte values", name, bytes));
    return found->second;
  }

  void start_autorun_kernels() {
    for (const model::KernelInfo& k : native_->program.kernels)
      if (k.autorun) start_autorun(k);
  }

  std::shared_ptr<const model::SdkNative> native_;
  bool ir_;
  std::chrono::milliseconds timeout_;
  runtime::ThreadRuntime runtime_;
  std::vector<Queues> phases_ = std::vector<Queues>(1);  // the launches between barriers
  std::map<std::string, std::unique_ptr<int64_t>> pipe_tokens_;
  std::vector<HostStream> drains_;
  std::set<std::string> launched_;
  std::map<std::string, LivePipe> live_;
  std::vector<HostStream> live_reads_;
  bool started_ = false;  // live_host_pipes() started the kernels
};

}  // namespace

std::unique_ptr<KernelBackend> make_sdk_thread_backend(const model::SdkSource& source, bool ir,
                                                       std::chrono::milliseconds timeout) {
  return make_sdk_thread_backend(std::make_shared<model::SdkNative>(model::build_sdk_native(
                                     source, ir ? model::SdkBuild::ir : model::SdkBuild::golden)),
                                 timeout);
}

std::unique_ptr<KernelBackend> make_sdk_thread_backend(
    std::shared_ptr<const model::SdkNative> native, std::chrono::milliseconds timeout) {
  return std::make_unique<SdkThreadBackend>(std::move(native), timeout);
}

}  // namespace threefold
