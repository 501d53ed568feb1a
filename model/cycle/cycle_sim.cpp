#define SC_INCLUDE_DYNAMIC_PROCESSES
#include "cycle/cycle_sim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <systemc>
#include <utility>

#include "cycle/timing_table.hpp"
#include "native/native_module.hpp"

// libsystemc's main() refers to sc_main; threefold's programs have their own main and drive the
// simulation through CycleSim::run, so this one is never called.
extern "C" int sc_main(int, char**) { return 0; }

namespace threefold::model {

struct CycleSimEvents {
  sc_core::sc_event kernels_done;
  sc_core::sc_event kernel_blocked;   // a kernel has begun to wait on a channel
  sc_core::sc_event autorun_blocked;  // an autorun kernel has begun to wait on a channel
};

namespace {

CycleSim* active_sim = nullptr;

Int4 read_trampoline(void* channel, int site) { return active_sim->kernel_read(channel, site); }
void write_trampoline(void* channel, Int4 value, int site) {
  active_sim->kernel_write(channel, value, site);
}

enum KernelState { idle = 0, running = 1, stalled_read = 2, stalled_write = 3 };

constexpr size_t kernel_stack_bytes = size_t(8) << 20;

}  // namespace

uint64_t KernelStats::stalled_cycles() const {
  uint64_t total = 0;
  for (const auto& [channel, cycles] : stalled_cycles_by_channel) total += cycles;
  return total;
}

struct CycleSim::Module {
  std::shared_ptr<NativeModule> native;
  std::vector<ChannelSite> sites;
  std::vector<LoopSite> loop_sites;
  uint64_t* cycles = nullptr;
  uint64_t* bytes = nullptr;
};

struct CycleSim::Channel {
  std::string name;
  int depth = 0;
  int index = 0;
  bool host_pipe = false;
  std::deque<FifoEntry> queue;
  sc_core::sc_event changed;
  std::set<std::string> writers, readers;
  ChannelStats stats;
  uint64_t last_change_cycle = 0;
  int fill_signal = -1;
};

struct CycleSim::Kernel {
  std::string name;
  size_t index = 0;  // in the activity timeline
  Module* module = nullptr;
  KernelStats stats;
  bool live = false;
  bool abort = false;
  bool autorun = false;
  uint64_t origin_cycle = 0;
  uint64_t invocation_busy = 0, invocation_bytes = 0;
  Channel* blocked_on = nullptr;
  bool blocked_write = false;
  int blocked_site = -1;
  int state_signal = -1, blocked_signal = -1, invocations_signal = -1;
  // The SystemC process serving this kernel's invocations in the current run, and its next one.
  bool worker_alive = false;
  bool retire = false;
  std::function<void()> next_body;
  sc_core::sc_event wake;
};

CycleSim::CycleSim(CycleSimOptions options)
    : options_(std::move(options)), events_(std::make_unique<CycleSimEvents>()) {
  if (active_sim) throw std::logic_error("one cycle model simulation at a time");
  active_sim = this;
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
}

CycleSim::~CycleSim() {
  if (active_sim == this) active_sim = nullptr;
}

void CycleSim::attach_sdk(const std::shared_ptr<NativeModule>& native,
                          std::vector<ChannelSite> sites,
                          const std::function<std::string(const std::string&)>& display_name) {
  for (ChannelSite& s : sites) s.kernel = display_name(s.kernel);
  attach_module(native, std::move(sites), display_name);
}

void CycleSim::attach(const std::shared_ptr<NativeModule>& native) {
  const TimingTable table = read_timing_table(*native);
  std::vector<ChannelSite> sites = table.sites;

  // The static check: one writer kernel and one reader kernel per channel.
  std::map<std::string, std::map<std::string, std::set<std::string>>> ends;  // channel, op
  std::map<std::string, bool> host_pipe;
  for (const ChannelSite& s : sites) {
    ends[s.channel][s.operation].insert(s.kernel + " at " + s.location);
    host_pipe[s.channel] = s.host_pipe;
  }
  for (const auto& [channel, ops] : ends) {
    for (const char* op : {"write", "read"}) {
      std::set<std::string> kernels;
      const auto found = ops.find(op);
      if (found != ops.end())
        for (const std::string& site : found->second)
          kernels.insert(site.substr(0, site.find(' ')));
      const bool host_end = host_pipe[channel] && found == ops.end();
      if (kernels.size() == 1 || host_end) continue;
      std::vector<std::string> where;
      if (found != ops.end()) where.assign(found->second.begin(), found->second.end());
      throw std::runtime_error(fmt::format(
          "{}: channel {} has {} {} kernel{}{}{}; a channel needs exactly one writer kernel and "
          "one "
          "reader kernel",
          native->path().filename().string(), channel, kernels.size(),
          std::string(op) == "write" ? "writer" : "reader", kernels.size() == 1 ? "" : "s",
          where.empty() ? "" : ": ", fmt::join(where, ", ")));
    }
  }
  attach_module(native, std::move(sites), [](const std::string& name) { return name; });
  native->function<void(Int4(*)(void*, int), void (*)(void*, Int4, int))>("tf_model_bind_runtime")(
      read_trampoline, write_trampoline);
}

void CycleSim::attach_module(const std::shared_ptr<NativeModule>& native,
                             std::vector<ChannelSite> sites,
                             const std::function<std::string(const std::string&)>& display_name) {
  auto module = std::make_unique<Module>();
  module->native = native;
  module->cycles = static_cast<uint64_t*>(native->symbol(cycles_counter_symbol));
  module->bytes = static_cast<uint64_t*>(native->symbol(global_bytes_counter_symbol));
  const TimingTable table = read_timing_table(*native);
  estimated_fmax_mhz_ =
      estimated_fmax_mhz_ == 0 ? table.fmax_mhz : std::min(estimated_fmax_mhz_, table.fmax_mhz);
  module->sites = std::move(sites);
  module->loop_sites = table.loop_sites;
  for (LoopSite& l : module->loop_sites) l.kernel = display_name(l.kernel);
  native->function<void(void (*)(int))>("tf_model_bind_yield")(
      [](int loop_site) { active_sim->kernel_yield(loop_site); });
  for (const KernelTiming& k : table.kernels) {
    const std::string name = display_name(k.name);
    if (kernels_.count(name))
      throw std::runtime_error(fmt::format("kernel {} is defined by two attached modules", name));
    auto kernel = std::make_unique<Kernel>();
    kernel->name = name;
    kernel->index = kernels_.size();
    kernel->stats.name = name;
    kernel->module = module.get();
    if (options_.record_waves) {
      kernel->state_signal = waves_.add_signal("kernels." + name, "state", 2);
      kernel->blocked_signal = waves_.add_signal("kernels." + name, "blocked_on_channel", 8);
      kernel->invocations_signal = waves_.add_signal("kernels." + name, "invocations", 32);
    }
    kernels_[name] = std::move(kernel);
  }
  modules_.push_back(std::move(module));
  if (options_.clock_mhz <= 0) options_.clock_mhz = estimated_fmax_mhz_;
  period_ps_ = uint64_t(std::llround(1e6 / options_.clock_mhz));
}

void CycleSim::declare_host_pipe(const void* address, const std::string& name, int depth,
                                 bool host_writes) {
  auto channel = std::make_unique<Channel>();
  channel->name = name;
  channel->depth = depth;
  channel->host_pipe = true;
  (host_writes ? channel->writers : channel->readers).insert("host");
  channels_[address] = std::move(channel);
}

void CycleSim::declare_channel(const void* address, const std::string& name, int depth) {
  auto channel = std::make_unique<Channel>();
  channel->name = name;
  channel->depth = depth;
  channels_[address] = std::move(channel);
}

int CycleSim::channel_entry(int op, void* channel, void* value, int bytes, int site) {
  return active_sim->kernel_channel(op, channel, value, bytes, site);
}

void CycleSim::declare_channel(const void* address, const std::string& name) {
  auto channel = std::make_unique<Channel>();
  channel->name = name;
  channel->depth = *static_cast<const int*>(address);
  channels_[address] = std::move(channel);
}

CycleSim::Channel& CycleSim::channel_at(const void* address, const Module* module, int site) {
  auto& slot = channels_[address];
  const bool fresh = !slot;
  if (fresh) {
    slot = std::make_unique<Channel>();
    slot->depth = *static_cast<const int*>(address);
  }
  Channel& c = *slot;
  if (c.name.empty() && module && site >= 0) c.name = module->sites[size_t(site)].channel;
  if (c.name.empty()) c.name = fmt::format("channel@{}", address);
  if (c.stats.name.empty()) {
    if (const auto o = options_.depth_overrides.find(c.name); o != options_.depth_overrides.end())
      c.depth = o->second;
    if (c.depth < 1)
      throw std::runtime_error(fmt::format("channel {}: depth {} (must be >= 1)", c.name, c.depth));
    c.index = int(channels_.size());
    c.stats.name = c.name;
    c.stats.depth = c.depth;
    c.stats.cycles_at_fill.assign(size_t(c.depth) + 1, 0);
    c.last_change_cycle = 0;  // a channel holds nothing from the start until first used
    for (const auto& m : modules_)
      for (const ChannelSite& s : m->sites)
        if (s.channel == c.name) (s.operation == "write" ? c.writers : c.readers).insert(s.kernel);
    if (options_.record_waves) {
      c.fill_signal = waves_.add_signal("channels." + c.name, "fill", 16);
    }
  }
  return c;
}

uint64_t CycleSim::now_cycles() const {
  return (sc_core::sc_time_stamp().value() / period_ps_) - start_cycle_;
}

uint64_t CycleSim::cycles_since_start() const { return started_ ? now_cycles() : 0; }

void CycleSim::wait_cycles(uint64_t cycles) {
  if (cycles > 0) sc_core::wait(sc_core::sc_time(double(cycles * period_ps_), sc_core::SC_PS));
}

void CycleSim::set_state(Kernel& k, int state, const Channel* on) {
  if (!options_.record_waves) return;
  const uint64_t t = sc_core::sc_time_stamp().value();
  waves_.change(k.state_signal, t, uint64_t(state));
  waves_.change(k.blocked_signal, t, on ? uint64_t(on->index) : 0);
}

void CycleSim::record_fill(Channel& c) {
  const size_t fill = c.queue.size();
  c.stats.max_fill = std::max(c.stats.max_fill, int(fill));
  if (options_.record_waves) {
    const uint64_t t = sc_core::sc_time_stamp().value();
    waves_.change(c.fill_signal, t, fill);
  }
}

void CycleSim::flush(Kernel& k) {
  uint64_t pending = std::exchange(*k.module->cycles, 0);
  k.invocation_bytes += std::exchange(*k.module->bytes, 0);
  k.invocation_busy += pending;
  if (options_.global_bytes_per_cycle > 0) {
    const auto floor_cycles =
        uint64_t(std::ceil(double(k.invocation_bytes) / options_.global_bytes_per_cycle));
    if (floor_cycles > k.invocation_busy) {
      pending += floor_cycles - k.invocation_busy;
      k.invocation_busy = floor_cycles;
    }
  }
  k.stats.busy_cycles += pending;
  if (activity_)
    activity_->add(k.index, ActivityTimeline::busy, now_cycles(), now_cycles() + pending);
  if (pending > 0) {
    wait_cycles(pending);
    current_ = &k;
  }
}

void CycleSim::stall(Kernel& k, Channel& c, bool write, int site) {
  k.blocked_on = &c;
  k.blocked_write = write;
  k.blocked_site = site;
  set_state(k, write ? stalled_write : stalled_read, &c);
  if (k.autorun) events_->autorun_blocked.notify(sc_core::SC_ZERO_TIME);
  events_->kernel_blocked.notify(sc_core::SC_ZERO_TIME);
  const uint64_t start = now_cycles();
  sc_core::wait(c.changed);
  current_ = &k;
  k.stats.stalled_cycles_by_channel[c.name + (write ? " (write)" : " (read)")] +=
      now_cycles() - start;
  if (activity_) activity_->add(k.index, ActivityTimeline::stalled, start, now_cycles());
  k.blocked_on = nullptr;
  set_state(k, running);
  if (k.abort) throw SimulationAborted{};
}

// The fill histogram counts, for each fill level, the cycles the FIFO spent at it; a change
// first closes the interval at the old level.
void CycleSim::close_interval(Channel& c) {
  const uint64_t now = now_cycles();
  c.stats.cycles_at_fill[c.queue.size()] += now - c.last_change_cycle;
  c.last_change_cycle = now;
}

// A value written in cycle T is readable from T + 1; both ends wake the other side's waiters.
void CycleSim::push(Channel& c, const void* value, int bytes, uint64_t origin_cycle) {
  close_interval(c);
  FifoEntry entry;
  std::memcpy(entry.bytes, value, size_t(std::clamp(bytes, 0, max_channel_payload_bytes)));
  entry.visible_cycle = now_cycles() + 1;
  entry.origin_cycle = origin_cycle;
  c.queue.push_back(entry);
  ++c.stats.writes;
  record_fill(c);
  c.changed.notify(sc_core::SC_ZERO_TIME);
}

FifoEntry CycleSim::pop(Channel& c) {
  close_interval(c);
  const FifoEntry entry = c.queue.front();
  c.queue.pop_front();
  ++c.stats.reads;
  record_fill(c);
  c.changed.notify(sc_core::SC_ZERO_TIME);
  return entry;
}

Int4 CycleSim::kernel_read(void* channel, int site) {
  Int4 value;
  kernel_channel(0, channel, &value, sizeof value, site);
  return value;
}

void CycleSim::kernel_write(void* channel, Int4 value, int site) {
  kernel_channel(2, channel, &value, sizeof value, site);
}

void CycleSim::check_cycle_limit(const Kernel& k, const std::string& where) {
  if (options_.max_cycles == 0 || now_cycles() <= options_.max_cycles) return;
  std::vector<std::string> running;
  for (const auto& [name, other] : kernels_)
    if (other->live && !other->autorun) running.push_back(name);
  throw RunawayError(fmt::format(
      "the run passed --max-cycles {} at cycle {} ({:.3f} us); kernel {} {}; still running: {}",
      options_.max_cycles, now_cycles(), double(now_cycles()) / options_.clock_mhz, k.name, where,
      running.empty() ? "only autorun kernels" : fmt::format("{}", fmt::join(running, ", "))));
}

void CycleSim::kernel_yield(int loop_site) {
  Kernel& k = *current_;
  if (k.abort) throw SimulationAborted{};
  flush(k);
  const auto& sites = k.module->loop_sites;
  check_cycle_limit(k, loop_site >= 0 && size_t(loop_site) < sites.size()
                           ? fmt::format("loops without channel operations in its loop at {}",
                                         sites[size_t(loop_site)].location)
                           : "loops without channel operations");
}

// A kernel's error ends the run: every process unwinds at its next wait (sc_stop would end
// SystemC for good, and a process may run many simulations).
void CycleSim::fail(std::exception_ptr error) {
  if (!failure_) failure_ = error;
  aborting_ = true;
  for (auto& [name, k] : kernels_)
    if (k->live) k->abort = true;
  for (auto& [address, c] : channels_) c->changed.notify(sc_core::SC_ZERO_TIME);
  events_->kernels_done.notify(sc_core::SC_ZERO_TIME);
}

int CycleSim::kernel_channel(int op, void* channel, void* value, int bytes, int site) {
  Kernel& k = *current_;
  if (k.abort) throw SimulationAborted{};
  flush(k);
  check_cycle_limit(k, fmt::format("was at its channel operation at {}", describe_site(k, site)));
  Channel& c = channel_at(channel, k.module, site);
  const size_t size = size_t(std::clamp(bytes, 0, max_channel_payload_bytes));
  switch (op) {
    case 0:  // blocking read
      for (;;) {
        if (!c.queue.empty()) {
          const uint64_t visible = c.queue.front().visible_cycle;
          if (visible <= now_cycles()) break;
          const uint64_t start = now_cycles();
          wait_cycles(visible - start);
          current_ = &k;
          k.stats.stalled_cycles_by_channel[c.name + " (read)"] += visible - start;
          if (activity_) activity_->add(k.index, ActivityTimeline::stalled, start, visible);
          continue;
        }
        stall(k, c, false, site);
      }
      [[fallthrough]];
    case 1: {  // non-blocking read: only what is readable this cycle
      if (c.queue.empty() || c.queue.front().visible_cycle > now_cycles()) {
        std::memset(value, 0, size);
        return 0;
      }
      const FifoEntry entry = pop(c);
      k.origin_cycle = entry.origin_cycle;
      std::memcpy(value, entry.bytes, size);
      return 1;
    }
    case 2:
      while (c.queue.size() >= size_t(c.depth)) stall(k, c, true, site);
      push(c, value, bytes, k.origin_cycle);
      return 1;
    case 3:
      if (c.queue.size() >= size_t(c.depth)) return 0;
      push(c, value, bytes, k.origin_cycle);
      return 1;
    default:
      throw std::logic_error(fmt::format("channel operation {}", op));
  }
}

void CycleSim::host_wait(Channel& c, const char* operation) {
  host_blocked_ = true;
  host_blocked_on_ =
      fmt::format("{} of host pipe {} ({}/{})", operation, c.name, c.queue.size(), c.depth);
  host_blocked_channel_ = &c;
  host_blocked_write_ = std::strcmp(operation, "write") == 0;
  sc_core::wait(c.changed);
  host_blocked_ = false;
  host_blocked_channel_ = nullptr;
  if (aborting_) throw SimulationAborted{};
}

void CycleSim::host_write(const void* channel, Int4 value, uint64_t origin_cycle) {
  Channel& c = channel_at(channel, nullptr, -1);
  while (c.queue.size() >= size_t(c.depth)) host_wait(c, "write");
  push(c, &value, sizeof value, origin_cycle);
}

void CycleSim::host_write_bytes(const void* channel, const void* value, int bytes,
                                uint64_t origin_cycle) {
  Channel& c = channel_at(channel, nullptr, -1);
  while (c.queue.size() >= size_t(c.depth)) host_wait(c, "write");
  push(c, value, bytes, origin_cycle);
}

FifoEntry CycleSim::host_read(const void* channel) {
  Channel& c = channel_at(channel, nullptr, -1);
  for (;;) {
    if (!c.queue.empty()) {
      const uint64_t visible = c.queue.front().visible_cycle;
      if (visible <= now_cycles()) break;
      wait_cycles(visible - now_cycles());
      continue;
    }
    host_wait(c, "read");
  }
  return pop(c);
}

std::optional<FifoEntry> CycleSim::try_host_read(const void* channel) {
  Channel& c = channel_at(channel, nullptr, -1);
  if (c.queue.empty() || c.queue.front().visible_cycle > now_cycles()) return std::nullopt;
  return pop(c);
}

bool CycleSim::kernels_stuck() const {
  for (const auto& [name, k] : kernels_) {
    if (!k->live) continue;
    if (!k->blocked_on) return false;
    const Channel& c = *k->blocked_on;
    if (k->blocked_write ? c.queue.size() < size_t(c.depth) : !c.queue.empty()) return false;
  }
  return true;
}

// Stuck only if it stays so once the processes woken in this delta have run (a queue's next
// launch starts in the delta after the kernel before it ends).
bool CycleSim::settled_stuck() {
  for (int delta = 0; delta < 3; ++delta) {
    if (!kernels_stuck()) return false;
    sc_core::wait(sc_core::SC_ZERO_TIME);
    if (aborting_) throw SimulationAborted{};
  }
  return kernels_stuck();
}

CycleSim::HostCall CycleSim::host_write_unless_stuck(const void* channel, const void* value,
                                                     int bytes, uint64_t origin_cycle,
                                                     uint64_t limit_cycles) {
  Channel& c = channel_at(channel, nullptr, -1);
  const uint64_t until = now_cycles() + limit_cycles;
  while (c.queue.size() >= size_t(c.depth)) {
    if (settled_stuck()) return HostCall::stuck;
    if (now_cycles() >= until) return HostCall::waited;
    sc_core::wait(sc_core::sc_time(double((until - now_cycles()) * period_ps_), sc_core::SC_PS),
                  c.changed | events_->kernel_blocked | events_->kernels_done);
    if (aborting_) throw SimulationAborted{};
  }
  push(c, value, bytes, origin_cycle);
  return HostCall::done;
}

CycleSim::HostCall CycleSim::host_read_unless_stuck(const void* channel, FifoEntry& entry,
                                                    uint64_t limit_cycles) {
  Channel& c = channel_at(channel, nullptr, -1);
  const uint64_t until = now_cycles() + limit_cycles;
  for (;;) {
    if (!c.queue.empty()) {
      const uint64_t visible = c.queue.front().visible_cycle;
      if (visible <= now_cycles()) {
        entry = pop(c);
        return HostCall::done;
      }
      wait_cycles(visible - now_cycles());
      continue;
    }
    if (settled_stuck()) return HostCall::stuck;
    if (now_cycles() >= until) return HostCall::waited;
    sc_core::wait(sc_core::sc_time(double((until - now_cycles()) * period_ps_), sc_core::SC_PS),
                  c.changed | events_->kernel_blocked | events_->kernels_done);
    if (aborting_) throw SimulationAborted{};
  }
}

CycleSim::Kernel& CycleSim::kernel_named(const std::string& name) {
  const auto found = kernels_.find(name);
  if (found == kernels_.end())
    throw std::runtime_error(fmt::format("no kernel {} in the attached modules", name));
  return *found->second;
}

void CycleSim::launch(const std::string& name, std::function<void()> body, uint64_t origin_cycle) {
  Kernel& k = kernel_named(name);
  if (k.live) throw std::logic_error(fmt::format("kernel {} launched while running", name));
  k.origin_cycle = origin_cycle;
  ++running_invocations_;
  spawn_kernel(k, std::move(body), false);
}

void CycleSim::launch_autorun(const std::string& name, std::function<void()> body) {
  spawn_kernel(kernel_named(name), std::move(body), true);
}

// One SystemC process per kernel and run serves all its invocations: SystemC keeps ~125 bytes of
// every process it ever spawned, so a process per invocation made a long stream's memory grow
// with its launches. An autorun kernel's invocation calls its body again each time it returns,
// until the run stops it.
void CycleSim::spawn_kernel(Kernel& k, std::function<void()> body, bool autorun) {
  k.live = true;
  k.abort = false;
  k.autorun = autorun;
  k.next_body = std::move(body);
  if (k.worker_alive) {
    k.wake.notify();  // immediate: the invocation starts in this delta, as a spawned one would
    return;
  }
  k.worker_alive = true;
  k.retire = false;
  sc_core::sc_spawn_options options;
  options.set_stack_size(kernel_stack_bytes);
  sc_core::sc_spawn(
      [this, &k] {
        for (;;) {
          while (!k.next_body && !k.retire) sc_core::wait(k.wake);
          if (!k.next_body) break;
          run_invocation(k, std::exchange(k.next_body, nullptr));
        }
        k.worker_alive = false;
      },
      sc_core::sc_gen_unique_name(k.name.c_str()), &options);
}

void CycleSim::run_invocation(Kernel& k, const std::function<void()>& body) {
  current_ = &k;
  set_state(k, running);
  try {
    do {
      k.invocation_busy = k.invocation_bytes = 0;
      body();
      flush(k);
      if (k.autorun) ++k.stats.invocations;
    } while (k.autorun && !k.abort);
  } catch (const SimulationAborted&) {
  } catch (...) {
    fail(std::current_exception());
  }
  set_state(k, idle);
  k.live = false;
  if (k.autorun) return;
  ++k.stats.invocations;
  if (options_.record_waves)
    waves_.change(k.invocations_signal, sc_core::sc_time_stamp().value(), k.stats.invocations);
  --running_invocations_;
  events_->kernels_done.notify(sc_core::SC_ZERO_TIME);
}

// The host's process has ended: each kernel's process ends once its invocation (if any) has.
void CycleSim::retire_workers() {
  for (auto& [name, k] : kernels_)
    if (k->worker_alive) {
      k->retire = true;
      k->wake.notify(sc_core::SC_ZERO_TIME);
    }
}

// The host's program has returned and every launched invocation has finished: the autorun
// kernels stop at their next channel operation (or where they wait).
void CycleSim::stop_autorun() {
  bool any = false;
  for (auto& [name, k] : kernels_)
    if (k->autorun && k->live) any = k->abort = true;
  if (!any) return;
  for (auto& [address, c] : channels_) c->changed.notify(sc_core::SC_ZERO_TIME);
}

// The launches are over; the run ends once every autorun kernel waits on a channel, on the
// cycle the last one begins to. One that keeps running never lets the run end: it is stopped at
// --max-cycles (RunawayError), named, instead of being cut off unseen.
void CycleSim::wait_for_autorun_to_block() {
  const auto running = [&] {
    std::vector<std::string> names;
    for (const auto& [name, k] : kernels_)
      if (k->autorun && k->live && !k->blocked_on) names.push_back(name);
    return names;
  };
  for (std::vector<std::string> names = running(); !names.empty(); names = running()) {
    if (options_.max_cycles != 0 && now_cycles() > options_.max_cycles)
      throw RunawayError(fmt::format(
          "the run passed --max-cycles {} at cycle {} ({:.3f} us): the launches ended but the "
          "autorun kernels {} never went idle (an autorun kernel ends a run waiting to read a "
          "channel)",
          options_.max_cycles, now_cycles(), double(now_cycles()) / options_.clock_mhz,
          fmt::join(names, ", ")));
    host_blocked_ = true;
    host_blocked_on_ = fmt::format("the autorun kernels {} to go idle", fmt::join(names, ", "));
    const uint64_t limit = options_.max_cycles == 0 ? uint64_t(1) << 40 : options_.max_cycles;
    const uint64_t until_limit = limit >= now_cycles() ? limit - now_cycles() + 1 : 1;
    sc_core::wait(sc_core::sc_time(double(until_limit * period_ps_), sc_core::SC_PS),
                  events_->autorun_blocked);
    host_blocked_ = false;
    if (aborting_) throw SimulationAborted{};
  }
}

void CycleSim::wait_kernel(const std::string& name) {
  const auto found = kernels_.find(name);
  if (found == kernels_.end()) return;
  while (found->second->live) {
    host_blocked_ = true;
    host_blocked_on_ = fmt::format("completion of {}", name);
    sc_core::wait(events_->kernels_done);
    host_blocked_ = false;
    if (aborting_) throw SimulationAborted{};
  }
}

void CycleSim::wait_kernels() {
  while (running_invocations_ > 0) {
    host_blocked_ = true;
    std::vector<std::string> live;
    for (const auto& [name, k] : kernels_)
      if (k->live && !k->autorun) live.push_back(name);
    host_blocked_on_ = fmt::format("completion of {}", fmt::join(live, ", "));
    sc_core::wait(events_->kernels_done);
    host_blocked_ = false;
    if (aborting_) throw SimulationAborted{};
  }
}

void CycleSim::spawn_host(std::function<void()> body) {
  ++live_host_threads_;
  sc_core::sc_spawn_options options;
  options.set_stack_size(kernel_stack_bytes);
  sc_core::sc_spawn(
      [this, body = std::move(body)] {
        try {
          body();
        } catch (const SimulationAborted&) {
        }
        --live_host_threads_;
        events_->kernels_done.notify(sc_core::SC_ZERO_TIME);
      },
      sc_core::sc_gen_unique_name("host_thread"), &options);
}

void CycleSim::wave_counter(const std::string& name, uint64_t value) {
  if (!options_.record_waves) return;
  auto [it, fresh] = counter_signals_.try_emplace(name, -1);
  if (fresh) {
    const size_t dot = name.rfind('.');
    it->second = waves_.add_signal(dot == std::string::npos ? "host" : name.substr(0, dot),
                                   name.substr(dot == std::string::npos ? 0 : dot + 1), 32);
  }
  waves_.change(it->second, sc_core::sc_time_stamp().value(), value);
}

void CycleSim::run(std::function<void()> host) {
  if (period_ps_ == 0) throw std::logic_error("attach a module before running");
  if (!started_) {
    // SystemC's time goes on across simulations in one process; this one counts from here.
    start_cycle_ = sc_core::sc_time_stamp().value() / period_ps_;
    if (sc_core::sc_time_stamp().value() % period_ps_ != 0) ++start_cycle_;
    started_ = true;
  }
  bool host_done = false;
  std::exception_ptr host_error;
  sc_core::sc_spawn_options options;
  options.set_stack_size(kernel_stack_bytes);
  sc_core::sc_spawn(
      [&] {
        // Start on a cycle boundary of this simulation's clock.
        const uint64_t stamp = sc_core::sc_time_stamp().value();
        const uint64_t boundary = (start_cycle_ + now_cycles()) * period_ps_;
        if (boundary < stamp)
          sc_core::wait(sc_core::sc_time(double(boundary + period_ps_ - stamp), sc_core::SC_PS));
        try {
          host();
          // The host's program is over once its own threads and every launch have finished.
          while (live_host_threads_ > 0 || running_invocations_ > 0) {
            host_blocked_ = true;
            host_blocked_on_ = "completion of the launched kernels and host threads";
            sc_core::wait(events_->kernels_done);
            host_blocked_ = false;
            if (aborting_) throw SimulationAborted{};
          }
          wait_for_autorun_to_block();
        } catch (const SimulationAborted&) {
        } catch (...) {
          host_error = std::current_exception();
        }
        host_done = true;
        stop_autorun();
        retire_workers();
      },
      sc_core::sc_gen_unique_name("host"), &options);
  sc_core::sc_start();
  if (failure_) {
    aborting_ = false;
    for (auto& [address, c] : channels_) c->queue.clear();
    std::rethrow_exception(std::exchange(failure_, nullptr));
  }
  if (!host_done || running_invocations_ > 0 || live_host_threads_ > 0) report_deadlock();
  for (const auto& [name, k] : kernels_)
    if (k->worker_alive)
      throw std::logic_error(fmt::format("kernel {}'s process outlived the run", name));
  if (host_error) std::rethrow_exception(host_error);
}

std::string CycleSim::describe_site(const Kernel& k, int site) const {
  if (site < 0 || size_t(site) >= k.module->sites.size()) return "?";
  return k.module->sites[size_t(site)].location;
}

namespace {

// The first cycle of the wait-for graph reached from a blocked call, as a path that ends where
// it starts; empty when every path ends at a kernel that is not waiting.
std::vector<std::string> wait_for_cycle(const std::vector<BlockedCall>& blocked,
                                        const std::map<std::string, std::string>& waits_for) {
  for (const BlockedCall& start : blocked) {
    std::vector<std::string> path{start.waiter};
    for (auto next = waits_for.find(start.waiter); next != waits_for.end();
         next = waits_for.find(next->second)) {
      const auto seen = std::find(path.begin(), path.end(), next->second);
      if (seen != path.end()) {
        std::vector<std::string> loop(seen, path.end());
        loop.push_back(next->second);
        return loop;
      }
      path.push_back(next->second);
    }
  }
  return {};
}

}  // namespace

void CycleSim::report_deadlock() {
  const uint64_t cycle = now_cycles();
  std::vector<BlockedCall> blocked;
  std::map<std::string, std::string> waits_for;  // waiter -> other end
  for (const auto& [name, k] : kernels_) {
    if (!k->live || !k->blocked_on) continue;
    const Channel& c = *k->blocked_on;
    BlockedCall b;
    b.waiter = name;
    b.operation = k->blocked_write ? "write" : "read";
    b.channel = c.name;
    b.fill = int(c.queue.size());
    b.depth = c.depth;
    b.location = describe_site(*k, k->blocked_site);
    const auto& other = k->blocked_write ? c.readers : c.writers;
    b.waits_for = other.empty() ? "nobody" : fmt::format("{}", fmt::join(other, ", "));
    if (other.size() == 1) {
      const auto o = kernels_.find(*other.begin());
      if (o != kernels_.end() && !o->second->live) {
        const bool ran = o->second->stats.invocations > 0;
        b.waits_for_finished = ran;
        b.waits_for_unlaunched = !ran;
      }
      waits_for[name] = *other.begin();
    }
    blocked.push_back(b);
  }
  std::string text = fmt::format("deadlock at cycle {} ({:.3f} us): every live kernel is blocked\n",
                                 cycle, double(cycle) / options_.clock_mhz);
  for (const BlockedCall& b : blocked)
    text +=
        fmt::format("  {} blocked on {} of channel {} ({}/{}) at {}, waiting for {}{}\n", b.waiter,
                    b.operation, b.channel, b.fill, b.depth, b.location, b.waits_for,
                    b.waits_for_finished ? " (which has finished: is an end packet missing?)"
                    : b.waits_for_unlaunched
                        ? " (not launched: the host waits before it launches it, if it ever does)"
                        : "");
  if (host_blocked_) {
    text += fmt::format("  host waiting for {}\n", host_blocked_on_);
    blocked.push_back({"host", host_blocked_on_, "", 0, 0, "", "", false});
    if (const Channel* c = host_blocked_channel_) {  // the host is a party of the cycle too
      const auto& other = host_blocked_write_ ? c->readers : c->writers;
      if (other.size() == 1) waits_for["host"] = *other.begin();
    }
  }
  const std::vector<std::string> loop = wait_for_cycle(blocked, waits_for);
  text += loop.empty()
              ? "no wait-for cycle among the kernels: a blocked kernel waits for one that has "
                "finished or has not been launched\n"
              : fmt::format("wait-for cycle: {}\n", fmt::join(loop, " -> "));
  // End the blocked processes by unwinding them, so the next simulation starts clean.
  aborting_ = true;
  for (auto& [name, k] : kernels_)
    if (k->live) k->abort = true;
  for (auto& [address, c] : channels_) c->changed.notify(sc_core::SC_ZERO_TIME);
  events_->kernels_done.notify(sc_core::SC_ZERO_TIME);
  sc_core::sc_start();
  aborting_ = false;
  for (auto& [address, c] : channels_) c->queue.clear();
  throw DeadlockError(text, blocked, cycle, loop);
}

std::vector<std::string> CycleSim::leftover_warnings() const {
  std::vector<std::string> warnings;
  for (const auto& [address, c] : channels_)
    if (!c->queue.empty())
      warnings.push_back(fmt::format(
          "channel {}: {} value{} left after every kernel finished (first: {}, {}, {}, {})",
          c->name, c->queue.size(), c->queue.size() == 1 ? "" : "s", int(c->queue.front().value[0]),
          int(c->queue.front().value[1]), int(c->queue.front().value[2]),
          int(c->queue.front().value[3])));
  return warnings;
}

void CycleSim::record_activity(double bin_us) {
  if (period_ps_ == 0) throw std::logic_error("attach a module before recording activity");
  activity_ = std::make_unique<ActivityTimeline>(
      std::max<uint64_t>(1, uint64_t(std::llround(bin_us * options_.clock_mhz))));
}

std::vector<KernelStats> CycleSim::kernel_stats() const {
  std::vector<KernelStats> stats;
  for (const auto& [name, k] : kernels_) {
    stats.push_back(k->stats);
    if (activity_) {
      stats.back().activity_bin_cycles = activity_->bin_cycles();
      stats.back().activity = activity_->bins(k->index);
    }
  }
  return stats;
}

std::vector<ChannelStats> CycleSim::channel_stats() const {
  std::vector<ChannelStats> stats;
  const uint64_t now = cycles_since_start();
  for (const auto& [address, c] : channels_) {
    ChannelStats s = c->stats;
    if (s.cycles_at_fill.empty()) {  // declared, never used: empty all along
      s.name = c->name;
      s.depth = c->depth;
      s.cycles_at_fill.assign(size_t(std::max(c->depth, 1)) + 1, 0);
    }
    if (now > c->last_change_cycle) s.cycles_at_fill[c->queue.size()] += now - c->last_change_cycle;
    stats.push_back(s);
  }
  std::sort(stats.begin(), stats.end(),
            [](const ChannelStats& a, const ChannelStats& b) { return a.name < b.name; });
  return stats;
}

}  // namespace threefold::model
