#pragma once
// The launch seam (DESIGN 7, 8): what every host program - a testbench file's and the seed
// designs' - asks of a build. "Launch kernel K with these arguments on queue Q; wait."
// Buffers are host memory the kernels see as __global pointers (the native builds share the
// process; an OpenCL build copies them in at the launch and out at finish() or wait()). Since a
// launch may start late, its buffers must live until the next finish() or wait().
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "cycle/cycle_sim.hpp"
#include "cycle/latency_histogram.hpp"

#include "runtime/work_item_executor.hpp"

namespace threefold {

struct KernelArg {
  enum class Kind { buffer, value, local_bytes, host_pipe } kind = Kind::value;
  std::span<std::byte> buffer;   // buffer: the host memory bound to the parameter
  std::string name;              // buffer or host pipe: its name, for reports
  uint64_t element_bytes = 1;    // buffer: its element size, for out-of-bounds reports
  std::vector<std::byte> value;  // value: the parameter's bytes (scalar, vector, struct)
  uint64_t local_bytes = 0;      // local_bytes: a __local pointer's size per work-group
  // buffer: which way its contents must travel, as the host program knows it. A build that
  // copies buffers (pocl) moves an input only to the device and an output only back.
  enum class Direction { both, to_device, from_device } direction = Direction::both;
};

struct KernelLaunch {
  std::string kernel;
  std::vector<KernelArg> args;            // in parameter order
  std::optional<runtime::NdRange> range;  // nullopt: a single-work-item launch
  int queue = 0;                          // launches on one queue run in order
  // The cycle model: the launch starts no earlier than this after the run's start (the host's
  // launch calls, one after another, each take the board's launch time); untimed builds ignore it.
  double start_delay_us = 0;
};

// A host pipe argument or an io("name") channel, fed by the host (`host_writes`) or drained by
// it: all at once (`input` before the run, up to `count` values after it), or value by value
// through write_stream_value / read_stream_value.
struct HostStream {
  std::string name;  // host pipe: the parameter's name; io channel: its io("name")
  bool host_writes = true;
  int value_bytes = 4;           // bytes per value
  std::vector<std::byte> input;  // host_writes: the values, back to back
  uint64_t count = 0;            // !host_writes: how many values the host reads at most
  // !host_writes: the host stops reading after a value that starts with these bytes (a stream
  // whose length only the kernels know, ended by a terminator); empty: it reads `count`.
  std::vector<std::byte> end_prefix;
  // Served while the kernels run (LiveHostPipes): no `input`, no `count`.
  bool live = false;
  int depth = 0;  // live: the pipe's capacity in values (clCreatePipe's); 0: the build's own
};

// Host pipes the host program reads and writes while the kernels run, value by value, as the
// SDK's clReadPipeIntelFPGA / clWritePipeIntelFPGA do (the OpenCL platform): bind_stream with
// `live`, launch, take live_host_pipes() on the host's thread, then call wait() on another
// thread while the host's thread calls these. A call that cannot happen at once waits until it
// can or until the kernels can go no further without the host ("stuck": every live kernel
// blocked on a channel that cannot serve it), and only then fails, so a host program that polls
// sees the kernels' progress without burning simulated time.
// A call that waits too long without the kernels being stuck (kernels that poll a channel never
// block) also fails, as `waited`: it says nothing about a deadlock.
class LiveHostPipes {
 public:
  enum class Call { done, stuck, waited };
  virtual ~LiveHostPipes() = default;
  virtual Call write(const std::string& pipe, std::span<const std::byte> value) = 0;
  virtual Call read(const std::string& pipe, std::span<std::byte> value) = 0;
  // The host makes no more pipe calls in this run: wait() ends without it.
  virtual void detach() = 0;
  // The host keeps failing on `pipe` while the kernels are stuck: wait() ends with the
  // deadlock report, the host's blocked call in it.
  virtual void give_up(const std::string& pipe, bool write) = 0;
};

struct BackendResult {
  std::map<std::string, std::vector<std::byte>> stream_outputs;  // by HostStream name
  std::vector<std::string> warnings;                             // values left in channels, ...
  std::map<std::string, int> channel_max_fill;
  uint64_t cycles = 0;  // the cycle model only: cycles from the first launch to the end
  double clock_mhz = 0;
  // The cycle model only: each kernel's busy, stalled and activity over time; each channel's fill.
  std::vector<model::KernelStats> kernel_stats;
  std::vector<model::ChannelStats> channel_stats;
  // The cycle model only: per stream the host read, each value's latency from the arrival of the
  // input it derives from to the host reading it.
  std::map<std::string, model::LatencyHistogram> stream_latency;
  // The cycle model only: per launch, in the order launch() was called, when it started and
  // ended (cycles since the first launch), its compute units together.
  struct LaunchSpan {
    uint64_t start_cycle = 0, end_cycle = 0;
  };
  std::vector<LaunchSpan> launch_spans;
};

// The host program's time, on the builds that model it (the cycle model): the program says
// what it spends and what it sees, the build places it in simulated time and reports it.
class HostClock {
 public:
  virtual ~HostClock() = default;
  virtual uint64_t now_cycles() const = 0;
  virtual double clock_mhz() const = 0;
  // A host-side cost figure of the board profile, e.g. "host_disparity_ns_per_event".
  virtual double host_figure(const std::string& name) const = 0;
  // The host works for `cycles`; `what` names it in the timing report.
  virtual void spend_cycles(uint64_t cycles, const std::string& what) = 0;
  // `events` input events entered the system now (the timeline's input series).
  virtual void input_arrived(uint64_t events) = 0;
  // A result leaves the host at `at_cycle` for input that arrived at `origin_cycle` (latency).
  virtual void output_produced(uint64_t origin_cycle, uint64_t at_cycle) = 0;
  // `events` came back from the device (the report's device-event count).
  virtual void device_events_received(uint64_t events) = 0;
};

// A host program drives a build through this, the way an OpenCL host drives a device: buffer
// transfers, launches on in-order queues, clFinish, host pipes value by value, and its own work.
// Launches may start late (at the next finish() or stream read), as clFlush allows.
class KernelBackend {
 public:
  virtual ~KernelBackend() = default;
  virtual void bind_stream(const HostStream& stream) = 0;
  virtual void launch(const KernelLaunch& launch) = 0;
  // Every launch so far has finished and the autorun kernels wait on empty channels. Throws the
  // runtime's DeadlockError or TimeoutError (golden) / model::DeadlockError (model).
  virtual BackendResult wait() = 0;
  virtual std::string execution_mode() const = 0;

  // clFinish on every queue: the launches so far have ended; the program goes on.
  virtual void finish() { throw_unsupported("finish between launches"); }
  // Launches after this start only once every launch before it has ended (clFinish between two
  // enqueues: a testbench's `wait: true`). Unlike finish() the host looks at nothing here, so a
  // build that runs the whole program at wait() may keep the order without stopping.
  virtual void barrier() { finish(); }
  // clEnqueueWrite/ReadBuffer of `bytes`: host memory is shared with the native builds, so only
  // a build that times the bus (the cycle model: PCIe) does anything.
  virtual void transfer_to_device(uint64_t /*bytes*/) {}
  virtual void transfer_from_device(uint64_t /*bytes*/) {}
  // A host pipe value by value (bind_stream first, with no input / no count): the write may
  // block while the pipe is full, the read until a value comes.
  virtual void write_stream_value(const std::string& name, std::span<const std::byte> value) {
    (void)name, (void)value;
    throw_unsupported("host pipe writes value by value");
  }
  struct StreamValue {
    std::vector<std::byte> bytes;
    uint64_t origin_cycle = 0;  // the cycle model: when the input it derives from arrived
  };
  virtual StreamValue read_stream_value(const std::string& name) {
    (void)name;
    throw_unsupported("host pipe reads value by value");
  }
  // Runs `program` as the host (in the cycle model: a simulated host thread). `spawn_host`
  // starts a second host thread inside it (a writer beside a reader); elsewhere it runs at once.
  virtual void run_host(const std::function<void()>& program) { program(); }
  virtual void spawn_host(const std::function<void()>& thread) { thread(); }
  // The host's simulated time, or nullptr where the build does not model the host.
  virtual HostClock* host_clock() { return nullptr; }
  // The live host pipes (after bind_stream with `live` and the launches), or nullptr where the
  // build has none.
  virtual LiveHostPipes* live_host_pipes() { return nullptr; }

 protected:
  [[noreturn]] void throw_unsupported(const std::string& what) const {
    throw std::logic_error(what + " is not available on this build yet (" + execution_mode() + ")");
  }
};

}  // namespace threefold
