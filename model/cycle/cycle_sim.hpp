#pragma once
// The cycle model's runtime (DESIGN 4.2, 4.3): kernels of timed native modules run as SystemC
// threads, channels are bounded FIFOs, time is counted in kernel clock cycles.
//
// Timing rules (each one a documented constant of the model):
// - A kernel runs ahead of SystemC time by the cycles its instrumented code counts and
//   synchronises at every channel operation, at global-memory bandwidth limits and at its end.
// - A channel write at cycle T into a FIFO with room completes at T; the value can be read from
//   T + 1 (one cycle through the FIFO). A read of an empty FIFO, or a write to a full one, stalls
//   the kernel until the other side moves; the stalled cycles are counted per channel.
// - A kernel's global-memory traffic is limited to the board's bandwidth: its invocation takes at
//   least bytes / (bytes per cycle) cycles.
// - A kernel invocation starts at the cycle the host launches it (launch overhead is the host
//   model's) and ends at its last counted cycle.
// Not thread-safe: one simulation is active per process at a time (SystemC's kernel is global),
// and one process may run many simulations one after another.
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cycle/activity_timeline.hpp"
#include "cycle/wave_recorder.hpp"
#include "native/instrument.hpp"

namespace threefold {
class SharedObject;
}

namespace threefold::model {

using NativeModule = threefold::SharedObject;

typedef int Int4 __attribute__((vector_size(16)));

inline constexpr int max_channel_payload_bytes = 64;

// One value in a FIFO: the seed designs' int4 (`value`) or any payload of up to 64 bytes.
struct FifoEntry {
  union {
    unsigned char bytes[max_channel_payload_bytes] = {};
    Int4 value;
  };
  uint64_t visible_cycle = 0;  // the first cycle a reader may take it
  uint64_t origin_cycle = 0;   // when the input this value derives from entered the device
};

struct ChannelStats {
  std::string name;
  int depth = 0;
  uint64_t writes = 0, reads = 0;
  int max_fill = 0;
  std::vector<uint64_t> cycles_at_fill;  // index: fill level, 0 .. depth
};

struct KernelStats {
  std::string name;
  uint64_t invocations = 0;
  uint64_t busy_cycles = 0;
  std::map<std::string, uint64_t> stalled_cycles_by_channel;  // "link (write)" -> cycles
  uint64_t stalled_cycles() const;
  // With CycleSim::record_activity: {busy, stalled} cycles per bin of activity_bin_cycles.
  uint64_t activity_bin_cycles = 0;
  std::vector<std::array<uint64_t, 2>> activity;
};

// One blocked call in a deadlock report.
struct BlockedCall {
  std::string waiter;     // a kernel, or "host"
  std::string operation;  // "read" / "write" / "completion of K"
  std::string channel;
  int fill = 0, depth = 0;
  std::string location;               // kernel source file:line of the call
  std::string waits_for;              // the kernel (or "host") at the other end
  bool waits_for_finished = false;    // the other end has run and ended
  bool waits_for_unlaunched = false;  // the other end has not been launched (yet)
};

class DeadlockError : public std::runtime_error {
 public:
  DeadlockError(std::string report, std::vector<BlockedCall> blocked, uint64_t cycle,
                std::vector<std::string> wait_for_loop = {})
      : std::runtime_error(std::move(report)),
        blocked_(std::move(blocked)),
        cycle_(cycle),
        wait_for_loop_(std::move(wait_for_loop)) {}
  const std::vector<BlockedCall>& blocked() const { return blocked_; }
  uint64_t cycle() const { return cycle_; }
  // The wait-for cycle as a path that ends where it starts; empty when there is none.
  const std::vector<std::string>& wait_for_loop() const { return wait_for_loop_; }

 private:
  std::vector<BlockedCall> blocked_;
  uint64_t cycle_;
  std::vector<std::string> wait_for_loop_;
};

// Thrown inside a deadlocked kernel's or the host's thread to end it.
struct SimulationAborted {};

struct CycleSimOptions {
  double clock_mhz = 0;               // the kernel clock: the estimated fmax unless given
  double global_bytes_per_cycle = 0;  // 0: unlimited
  // Depth of every channel by name, overriding the declared one (depth search, --depth).
  std::map<std::string, int> depth_overrides;
  bool record_waves = false;
  uint64_t max_cycles = 0;  // 0: none; a run going past it ends with RunawayError
};

// A run that reached CycleSimOptions::max_cycles: names the kernels still running and, for one
// looping without channel operations, its loop.
class RunawayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CycleSim {
 public:
  explicit CycleSim(CycleSimOptions options);
  ~CycleSim();
  CycleSim(const CycleSim&) = delete;
  CycleSim& operator=(const CycleSim&) = delete;

  // Binds the module's channel calls to this simulation and reads its timing table (site
  // numbers, fmax). Checks every channel has one writer kernel and one reader kernel.
  void attach(const std::shared_ptr<NativeModule>& module);
  double clock_mhz() const { return options_.clock_mhz; }
  void set_global_bytes_per_cycle(double bytes) { options_.global_bytes_per_cycle = bytes; }
  double estimated_fmax_mhz() const { return estimated_fmax_mhz_; }
  // Keep each kernel's busy and stalled cycles over time, in bins of about bin_us (after
  // attach: the clock is known then); KernelStats::activity.
  void record_activity(double bin_us);

  // A host-side FIFO (a host pipe): the kernel sees `address` as its tf_channel*.
  void declare_host_pipe(const void* address, const std::string& name, int depth, bool host_writes);

  // A kernel channel the host side will touch before any kernel does (an RTL adapter).
  void declare_channel(const void* address, const std::string& name);
  // A channel of a user's kernel file, with its depth (overridable by name).
  void declare_channel(const void* address, const std::string& name, int depth);
  // A module of a user's kernel file: its channel sites come from the front end, not the
  // timing table; kernels are named as reports show them ("consumer[2]").
  void attach_sdk(const std::shared_ptr<NativeModule>& module, std::vector<ChannelSite> sites,
                  const std::function<std::string(const std::string&)>& display_name);

  // --- From inside the simulation (the host's process) ---
  // Starts an invocation of `kernel` (a kernel of an attached module) running `body`, which
  // calls the native function. `origin_cycle` tags what it writes to channels.
  void launch(const std::string& kernel, std::function<void()> body, uint64_t origin_cycle);
  // Waits until every launched invocation has finished.
  void wait_kernels();
  // Waits until `kernel` has no invocation running.
  void wait_kernel(const std::string& kernel);
  // An autorun kernel: started now, started again each time it returns; stopped (wherever it is)
  // once the host's program has returned and every launched invocation has finished.
  void launch_autorun(const std::string& kernel, std::function<void()> body);
  // Bytes in and out of a host pipe (any payload size).
  void host_write_bytes(const void* channel, const void* value, int bytes, uint64_t origin_cycle);
  std::optional<FifoEntry> try_host_read_now(const void* channel) { return try_host_read(channel); }
  // Another host thread (e.g. the one feeding a host pipe while this one drains the other).
  void spawn_host(std::function<void()> body);
  void wait_cycles(uint64_t cycles);
  uint64_t now_cycles() const;
  void host_write(const void* channel, Int4 value, uint64_t origin_cycle);
  FifoEntry host_read(const void* channel);
  // A value readable now, without waiting (an RTL adapter polls once per clock cycle).
  std::optional<FifoEntry> try_host_read(const void* channel);
  // A host pipe call that waits until it can happen, or until the kernels are stuck (every live
  // kernel blocked on a channel that cannot serve it: nothing changes without the host), or at
  // most `limit_cycles` (kernels that poll never block): the OpenCL platform's non-blocking host
  // pipe calls (backends/kernel_backend.hpp).
  enum class HostCall { done, stuck, waited };
  HostCall host_write_unless_stuck(const void* channel, const void* value, int bytes,
                                   uint64_t origin_cycle, uint64_t limit_cycles);
  HostCall host_read_unless_stuck(const void* channel, FifoEntry& entry, uint64_t limit_cycles);
  bool kernels_stuck() const;
  // The period of the kernel clock, for clocking RTL in step with the model.
  uint64_t period_ps() const { return period_ps_; }

  // Runs `host` as the host's SystemC process until nothing is left to do. Throws
  // DeadlockError when every live process is blocked on a channel, after ending them.
  void run(std::function<void()> host);

  // Data left in channels after a run whose kernels all finished: one line each.
  std::vector<std::string> leftover_warnings() const;

  std::vector<KernelStats> kernel_stats() const;
  std::vector<ChannelStats> channel_stats() const;
  uint64_t cycles_since_start() const;  // cycles since this simulation's first run
  const WaveRecorder& waves() const { return waves_; }
  // Counters the host model adds to the waveform ("host.input_events", ...).
  void wave_counter(const std::string& name, uint64_t value);

  // The runtime's entry points (called from the modules' shims).
  // A user's kernel's channel operation (tf_sdk_channel): op 0 read, 1 non-blocking read,
  // 2 write, 3 non-blocking write; returns 1 when it happened.
  int kernel_channel(int op, void* channel, void* value, int bytes, int site);
  // kernel_channel of the active simulation, for binding a module's shim.
  static int channel_entry(int op, void* channel, void* value, int bytes, int site);
  Int4 kernel_read(void* channel, int site);
  // From a loop latch of a kernel that counted many cycles without synchronising.
  void kernel_yield(int loop_site);
  void kernel_write(void* channel, Int4 value, int site);

 private:
  struct Channel;
  struct Kernel;
  struct Module;
  Channel& channel_at(const void* address, const Module* module, int site);
  void flush(Kernel& k);
  void stall(Kernel& k, Channel& c, bool write, int site);
  void set_state(Kernel& k, int state, const Channel* on = nullptr);
  void record_fill(Channel& c);
  void close_interval(Channel& c);
  void host_wait(Channel& c, const char* operation);  // the host blocked on a host pipe
  bool settled_stuck();
  void push(Channel& c, const void* value, int bytes, uint64_t origin_cycle);
  void stop_autorun();
  void wait_for_autorun_to_block();
  Kernel& kernel_named(const std::string& name);
  void spawn_kernel(Kernel& k, std::function<void()> body, bool autorun);
  void run_invocation(Kernel& k, const std::function<void()>& body);
  void retire_workers();
  void check_cycle_limit(const Kernel& k, const std::string& where);
  void fail(std::exception_ptr error);
  void attach_module(const std::shared_ptr<NativeModule>& native, std::vector<ChannelSite> sites,
                     const std::function<std::string(const std::string&)>& display_name);
  FifoEntry pop(Channel& c);
  std::string describe_site(const Kernel& k, int site) const;
  [[noreturn]] void report_deadlock();

  CycleSimOptions options_;
  double estimated_fmax_mhz_ = 0;
  uint64_t period_ps_ = 0;
  uint64_t start_cycle_ = 0;
  bool started_ = false;
  bool aborting_ = false;
  std::vector<std::unique_ptr<Module>> modules_;
  std::map<std::string, std::unique_ptr<Kernel>> kernels_;
  std::map<const void*, std::unique_ptr<Channel>> channels_;
  Kernel* current_ = nullptr;
  int running_invocations_ = 0;
  int live_host_threads_ = 0;
  bool host_blocked_ = false;
  std::string host_blocked_on_;
  const Channel* host_blocked_channel_ = nullptr;  // a host pipe the host waits on, or none
  bool host_blocked_write_ = false;
  std::exception_ptr failure_;
  std::unique_ptr<struct CycleSimEvents> events_;
  std::unique_ptr<ActivityTimeline> activity_;
  WaveRecorder waves_;
  std::map<std::string, int> counter_signals_;
};

}  // namespace threefold::model
