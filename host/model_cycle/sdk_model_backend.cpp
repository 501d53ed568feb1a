#include "model_cycle/sdk_model_backend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "backends/host_pipe_mailbox.hpp"
#include "backends/kernel_arguments.hpp"
#include "cycle/cycle_sim.hpp"
#include "cycle/timing_table.hpp"
#include "estimator/channel_graph.hpp"
#include "native/sdk_native_build.hpp"
#include "runtime/bounds_check.hpp"
#include "runtime/work_item_executor.hpp"

namespace threefold {
namespace {

// Testbench runs are short: fine bins, which widen (in pairs) as a run grows.
constexpr double activity_bin_us = 0.1;

constexpr int host_pipe_depth = 16;
// A live host pipe call waits at most this long for kernels that are not stuck (they may poll
// a channel for ever) before it fails: about 25 us at 400 MHz, a polling host's interval.
constexpr uint64_t host_call_limit_cycles = 10000;

struct Invocation {
  const model::SdkEntry* entry = nullptr;
  std::string name;  // the CycleSim kernel: "consumer[2]"
  std::unique_ptr<NativeArguments> args;
  std::optional<runtime::NdRange> range;
  int simd = 1;
  int latency_cycles = 0;
  uint64_t first_group = 0, group_stride = 1;  // NDRange: its compute unit's share of the groups
};

// The cycles counter of the module, for the NDRange issue and drain cycles.
uint64_t* cycles_counter = nullptr;
int drain_latency_cycles = 0;

unsigned long model_work_item(int query, unsigned dimension) {
  return tf_rt_work_item(query, dimension);
}

void model_barrier(unsigned flags) {
  bool first = true;
  for (unsigned d = 0; d < 3; ++d)
    first = first && tf_rt_work_item(int(runtime::WorkItemQuery::local_id), d) == 0;
  if (first && cycles_counter) *cycles_counter += uint64_t(drain_latency_cycles);
  tf_rt_barrier(flags);
}

// A host pipe's transfer time per value, exact over many values (3.5 cycles a word is 7 cycles
// every two words, not 4 every one). A transfer starts when the previous one has ended, or now.
class WordPacing {
 public:
  explicit WordPacing(double cycles_per_word) : cycles_(cycles_per_word) {}
  void transfer(model::CycleSim& sim) {
    if (cycles_ <= 0) return;
    free_at_ = std::max(free_at_, double(sim.now_cycles())) + cycles_;
    const auto end = uint64_t(std::llround(free_at_));
    if (end > sim.now_cycles()) sim.wait_cycles(end - sim.now_cycles());
  }

 private:
  double cycles_;
  double free_at_ = 0;
};

class SdkModelBackend final : public KernelBackend, private LiveHostPipes {
 public:
  SdkModelBackend(std::shared_ptr<const model::SdkNative> native, const SdkModelOptions& options)
      : native_(std::move(native)), options_(options) {
    runtime::clear_buffers();  // the buffers of an earlier run are gone
  }

  std::string execution_mode() const override {
    return "cycle model: HLS-transformed IR, timed, kernels as SystemC threads on bounded FIFOs";
  }

  void bind_stream(const HostStream& stream) override { streams_.push_back(stream); }

  // The calls go through the mailbox to the simulated host thread that serves them (serve_live).
  LiveHostPipes* live_host_pipes() override {
    for (const HostStream& s : streams_)
      if (s.live) return this;
    return nullptr;
  }

  void launch(const KernelLaunch& launch) override {
    for (const KernelArg& arg : launch.args)
      if (arg.kind == KernelArg::Kind::buffer)
        runtime::register_buffer(arg.buffer.data(), arg.buffer.size(), arg.name, arg.element_bytes);
    const model::KernelInfo* kernel = native_->program.kernel(launch.kernel);
    const auto entries = native_->entries_of(launch.kernel);
    if (!kernel || entries.empty()) throw std::invalid_argument("no kernel " + launch.kernel);
    std::vector<std::unique_ptr<Invocation>> invocations;
    for (size_t unit = 0; unit < entries.size(); ++unit) {
      auto inv = std::make_unique<Invocation>();
      inv->entry = entries[unit];
      inv->name = model::display_kernel_name(entries[unit]->function);
      inv->simd = kernel->simd_work_items;
      inv->range = launch.range;
      inv->args = std::make_unique<NativeArguments>(
          launch.args, [this](const std::string& pipe) { return pipe_token(pipe); });
      invocations.push_back(std::move(inv));
    }
    // The work-item executor keeps its state per OS thread, and SystemC's processes share one:
    // units side by side may only interleave where no work-item waits (no channel operations).
    if (launch.range && invocations.size() > 1)
      for (const model::RuntimeSite& site : native_->sites)
        if (site.function.rfind(launch.kernel + ".cu", 0) == 0)
          throw std::invalid_argument(fmt::format(
              "{}: an NDRange kernel with num_compute_units and channel operations ({}) on the "
              "cycle model (not supported yet: the units' work-items would interleave)",
              launch.kernel, site.location));
    // Work-group g runs on compute unit g mod N, the units side by side.
    if (launch.range)
      for (size_t unit = 0; unit < invocations.size(); ++unit) {
        invocations[unit]->first_group = unit;
        invocations[unit]->group_stride = invocations.size();
      }
    phases_.back()[launch.queue].push_back(
        {spans_.size(), std::move(invocations), launch.start_delay_us});
    spans_.emplace_back();
  }

  void barrier() override { phases_.emplace_back(); }

  BackendResult wait() override {
    // However the run ends, the host's later pipe calls fail at once.
    struct CloseMailbox {
      HostPipeMailbox& mailbox;
      ~CloseMailbox() { mailbox.close(); }
    } closer{mailbox_};
    model::CycleSimOptions sim_options;
    sim_options.clock_mhz = options_.clock_mhz;
    sim_options.depth_overrides = options_.depths;
    sim_options.max_cycles = options_.max_cycles;
    model::CycleSim sim(sim_options);
    std::vector<model::ChannelSite> sites;
    for (const model::RuntimeSite& s : native_->sites)
      sites.push_back({s.function, s.channel,
                       s.operation.find("read") != std::string::npos ? "read" : "write", s.location,
                       s.argument});
    sim.attach_sdk(native_->object, sites, model::display_kernel_name);
    sim.record_activity(activity_bin_us);
    native_->bind(model::CycleSim::channel_entry, model_work_item, model_barrier);
    native_->bind_checks(tf_rt_bounds_check, tf_rt_division_check);
    std::vector<runtime::AccessSite> access_sites;
    for (const model::SdkAccessSite& s : native_->access_sites)
      access_sites.push_back({s.function, s.parameter, s.location, s.store, s.helper});
    runtime::set_access_sites(std::move(access_sites));
    cycles_counter = static_cast<uint64_t*>(native_->object->symbol(model::cycles_counter_symbol));
    for (const model::KernelTiming& k : model::read_timing_table(*native_->object).kernels)
      latency_[k.name] = k.straight_line_latency_cycles;
    for (const model::ChannelInfo& c : native_->program.channels) {
      auto* base = static_cast<std::byte*>(native_->channel_address(c.name));
      for (uint64_t i = 0; i < c.elements(); ++i)
        sim.declare_channel(base + i * c.payload_bytes, c.element_name(i),
                            c.depth > 0 ? c.depth : 1);
    }
    for (const HostStream& s : streams_)
      if (!io_channel(s.name))
        sim.declare_host_pipe(pipe_token(s.name), s.name,
                              s.live && s.depth > 0 ? s.depth : host_pipe_depth, s.host_writes);

    BackendResult result;
    sim.run([&] {
      for (const model::KernelInfo& k : native_->program.kernels)
        if (k.autorun)
          for (const model::SdkEntry* e : native_->entries_of(k.name)) {
            auto* fn = native_->object->function<void(void**)>(e->launch_symbol.c_str());
            sim.launch_autorun(model::display_kernel_name(e->function), [fn] { fn(nullptr); });
          }
      const double word_cycles = options_.host_pipe_ns_per_word * sim.clock_mhz() / 1e3;
      bool live = false;
      for (const HostStream& s : streams_) {
        void* address = stream_address(s.name);
        if (s.live) {
          live = true;
        } else if (s.host_writes) {
          sim.spawn_host([&sim, &s, address, word_cycles] {
            WordPacing pacing(word_cycles);
            for (size_t at = 0; at + size_t(s.value_bytes) <= s.input.size();
                 at += size_t(s.value_bytes)) {
              pacing.transfer(sim);
              sim.host_write_bytes(address, s.input.data() + at, s.value_bytes, sim.now_cycles());
            }
          });
        } else {
          // Drained as the kernels write; a stream that delivers fewer values than the host
          // reads leaves the host waiting, which the deadlock report names.
          sim.spawn_host([&sim, &s, address, &result, word_cycles] {
            std::vector<std::byte>& out = result.stream_outputs[s.name];
            model::LatencyHistogram& latency = result.stream_latency[s.name];
            WordPacing pacing(word_cycles);
            for (uint64_t got = 0; got < s.count; ++got) {
              const model::FifoEntry entry = sim.host_read(address);
              pacing.transfer(sim);
              const auto* bytes = reinterpret_cast<const std::byte*>(entry.bytes);
              out.insert(out.end(), bytes, bytes + s.value_bytes);
              if (!s.end_prefix.empty() && s.end_prefix.size() <= size_t(s.value_bytes) &&
                  std::memcmp(bytes, s.end_prefix.data(), s.end_prefix.size()) == 0)
                break;
              latency.add(sim.now_cycles() - std::min(entry.origin_cycle, sim.now_cycles()));
            }
          });
        }
      }
      start_phase(sim, 0);
      if (live) {
        double last_start_us = 0;
        for (const Queues& phase : phases_)
          for (const auto& [queue, launches] : phase)
            for (const Launched& l : launches)
              last_start_us = std::max(last_start_us, l.start_delay_us);
        const auto first_cycle = uint64_t(std::llround(last_start_us * sim.clock_mhz())) + 1;
        sim.spawn_host(
            [this, &sim, word_cycles, first_cycle] { serve_live(sim, word_cycles, first_cycle); });
      }
    });
    cycles_counter = nullptr;
    // A live pipe's values the host has not read yet are the run's output.
    for (const HostStream& s : streams_)
      if (s.live && !s.host_writes)
        while (const auto entry = sim.try_host_read(stream_address(s.name))) {
          const auto* bytes = reinterpret_cast<const std::byte*>(entry->bytes);
          result.stream_outputs[s.name].insert(result.stream_outputs[s.name].end(), bytes,
                                               bytes + s.value_bytes);
        }
    for (const model::ChannelStats& c : sim.channel_stats())
      result.channel_max_fill[c.name] = c.max_fill;
    result.warnings = sim.leftover_warnings();
    result.cycles = sim.cycles_since_start();
    result.clock_mhz = sim.clock_mhz();
    result.kernel_stats = sim.kernel_stats();
    result.channel_stats = sim.channel_stats();
    result.launch_spans = spans_;
    return result;
  }

 private:
  // Per queue, its launches in order, each as its invocations (one per compute unit).
  struct Launched {
    size_t span = 0;  // its index in spans_
    std::vector<std::unique_ptr<Invocation>> invocations;
    double start_delay_us = 0;
  };
  using Queues = std::map<int, std::vector<Launched>>;

  // The queues of one phase (the launches between two barriers) as host threads side by side;
  // the one that drains last starts the next phase, on the cycle its last kernel ended.
  void start_phase(model::CycleSim& sim, size_t index) {
    if (index >= phases_.size()) return;
    Queues& phase = phases_[index];
    if (phase.empty()) return start_phase(sim, index + 1);
    auto remaining = std::make_shared<size_t>(phase.size());
    for (auto& [queue, launches] : phase)
      sim.spawn_host([this, &sim, &launches = launches, remaining, index] {
        for (Launched& launched : launches) {
          const auto start = uint64_t(std::llround(launched.start_delay_us * sim.clock_mhz()));
          if (start > sim.now_cycles()) sim.wait_cycles(start - sim.now_cycles());
          spans_[launched.span].start_cycle = sim.now_cycles();
          for (auto& inv : launched.invocations)
            sim.launch(
                inv->name, [this, inv = inv.get()] { run(*inv); }, sim.now_cycles());
          for (auto& inv : launched.invocations) sim.wait_kernel(inv->name);
          spans_[launched.span].end_cycle = sim.now_cycles();
        }
        if (--*remaining == 0) start_phase(sim, index + 1);
      });
  }

  // The simulated host thread of the live host pipes: each call of the host program, in the
  // simulation's time, from `first_cycle` until the host detaches. A call that succeeds takes the
  // pipe's time per value; one that gives up blocks for good, which the simulation reports as the
  // deadlock.
  void serve_live(model::CycleSim& sim, double word_cycles, uint64_t first_cycle) {
    sim.wait_cycles(first_cycle);  // every launch is under way: the host's calls find them
    WordPacing pacing(word_cycles);
    for (;;) {
      HostPipeMailbox::Call call = mailbox_.next();
      HostPipeMailbox::Answer answer;
      void* address = call.kind == HostPipeMailbox::Kind::detach ? nullptr : pipe_token(call.pipe);
      switch (call.kind) {
        case HostPipeMailbox::Kind::detach:
          mailbox_.answer({model::CycleSim::HostCall::done, {}});
          return;
        case HostPipeMailbox::Kind::give_up:
          mailbox_.answer({model::CycleSim::HostCall::done, {}});
          if (call.write)
            sim.host_write_bytes(address, call.bytes.data(), int(call.bytes.size()),
                                 sim.now_cycles());
          else
            sim.host_read(address);
          return;
        case HostPipeMailbox::Kind::write:
          answer.call = sim.host_write_unless_stuck(address, call.bytes.data(),
                                                    int(call.bytes.size()), sim.now_cycles(),
                                                    host_call_limit_cycles);
          break;
        case HostPipeMailbox::Kind::read: {
          model::FifoEntry entry;
          answer.call = sim.host_read_unless_stuck(address, entry, host_call_limit_cycles);
          if (answer.call == model::CycleSim::HostCall::done) {
            const auto* bytes = reinterpret_cast<const std::byte*>(entry.bytes);
            answer.bytes.assign(bytes, bytes + call.bytes.size());
          }
          break;
        }
      }
      if (answer.call == model::CycleSim::HostCall::done) pacing.transfer(sim);
      mailbox_.answer(std::move(answer));
    }
  }

  static Call call_of(model::CycleSim::HostCall c) {
    return c == model::CycleSim::HostCall::done    ? Call::done
           : c == model::CycleSim::HostCall::stuck ? Call::stuck
                                                   : Call::waited;
  }
  Call write(const std::string& pipe, std::span<const std::byte> value) override {
    return call_of(
        mailbox_.call({HostPipeMailbox::Kind::write, pipe, true, {value.begin(), value.end()}})
            .call);
  }
  Call read(const std::string& pipe, std::span<std::byte> value) override {
    HostPipeMailbox::Answer a = mailbox_.call(
        {HostPipeMailbox::Kind::read, pipe, false, std::vector<std::byte>(value.size())});
    if (a.call == model::CycleSim::HostCall::done)
      std::copy(a.bytes.begin(), a.bytes.end(), value.begin());
    return call_of(a.call);
  }
  void detach() override { mailbox_.call({HostPipeMailbox::Kind::detach, {}, false, {}}); }
  void give_up(const std::string& pipe, bool write) override {
    mailbox_.call({HostPipeMailbox::Kind::give_up, pipe, write, std::vector<std::byte>(4)});
  }

  void run(Invocation& inv) {
    auto* entry = native_->object->function<void(void**)>(inv.entry->launch_symbol.c_str());
    void** args = inv.args->pointers();
    // SystemC's processes share one thread, so the executor's per-thread state cannot tell them
    // apart: a single work-item answers the executor's defaults (ids 0, sizes 1) by itself.
    if (!inv.range) {
      entry(args);
      return;
    }
    drain_latency_cycles = latency_of(inv.entry->function);
    uint64_t issued = 0;
    const runtime::WorkItemOptions options{
        native_->uses_barriers, 256 * 1024, inv.first_group, inv.group_stride, {}};
    runtime::run_work_items(*inv.range, options, [&] {
      entry(args);
      if (++issued % uint64_t(inv.simd) == 0) *cycles_counter += 1;
    });
    if (issued % uint64_t(inv.simd) != 0) *cycles_counter += 1;
    *cycles_counter += uint64_t(drain_latency_cycles);
  }

  int latency_of(const std::string& function) const {
    if (auto it = latency_.find(function); it != latency_.end()) return it->second;
    return 0;
  }

  const model::ChannelInfo* io_channel(const std::string& name) const {
    for (const model::ChannelInfo& c : native_->program.channels)
      if (c.io == name) return &c;
    return nullptr;
  }

  void* stream_address(const std::string& name) {
    if (const model::ChannelInfo* c = io_channel(name)) return native_->channel_address(c->name);
    return pipe_token(name);
  }

  void* pipe_token(const std::string& name) {
    auto& token = pipe_tokens_[name];
    if (!token) token = std::make_unique<int64_t>(0);
    return token.get();
  }

  std::shared_ptr<const model::SdkNative> native_;
  SdkModelOptions options_;
  std::vector<HostStream> streams_;
  std::vector<Queues> phases_ = std::vector<Queues>(1);  // the launches between barriers
  std::vector<BackendResult::LaunchSpan> spans_;
  std::map<std::string, std::unique_ptr<int64_t>> pipe_tokens_;
  std::map<std::string, int> latency_;
  HostPipeMailbox mailbox_;
};

}  // namespace

std::unique_ptr<KernelBackend> make_sdk_model_backend(const model::SdkSource& source,
                                                      const SdkModelOptions& options) {
  return make_sdk_model_backend(
      std::make_shared<model::SdkNative>(model::build_sdk_native(source, model::SdkBuild::timed)),
      options);
}

std::unique_ptr<KernelBackend> make_sdk_model_backend(
    std::shared_ptr<const model::SdkNative> native, const SdkModelOptions& options) {
  return std::make_unique<SdkModelBackend>(std::move(native), options);
}

}  // namespace threefold
