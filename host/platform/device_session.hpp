#pragma once
// What runs a host program's commands on one threefold device: the golden build (kernels as
// threads, the reference) or the cycle model of a board (timed). Commands run lazily: a kernel
// runs when the host needs a result (clFinish, a blocking transfer or map, clWaitForEvents, an
// event's status), together with every kernel enqueued on any queue by then, so kernels that
// talk over channels run side by side whatever the order they were enqueued in. Transfers and
// fills run as soon as every command before them on their queue has ended. A host pipe call
// starts its kernel's run live instead (host_pipe_call).
//
// The model device keeps the board's time: a transfer takes the board profile's PCIe latency
// plus its bytes at the PCIe bandwidth, a run of kernels its modelled cycles at the estimated
// fmax, its kernels launched one kernel-launch time after another; commands are placed one after
// another on the device's timeline (transfers do not overlap kernels), and events' profiling times
// are that timeline's.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "backends/kernel_backend.hpp"
#include "cycle/board_profile.hpp"
#include "cycle/cycle_sim.hpp"
#include "frontend/sdk_frontend.hpp"
#include "platform/opencl_api.hpp"

namespace threefold::model {
struct SdkNative;
}

namespace threefold::platform {

enum class DeviceKind { golden, model };

// A program built for the platform's devices: the front end's description of its kernels, and
// each device's native build, made on first use and shared by every run.
class BuiltProgram {
 public:
  BuiltProgram(model::SdkSource source, model::SdkProgram program);
  const model::SdkSource& source() const { return source_; }
  const model::SdkProgram& program() const { return program_; }
  std::shared_ptr<const model::SdkNative> native(DeviceKind kind);

 private:
  model::SdkSource source_;
  model::SdkProgram program_;
  std::mutex mutex_;
  std::map<DeviceKind, std::shared_ptr<const model::SdkNative>> natives_;
};

// clSetEventCallback's: called once the event has `on_status` (or an error).
struct EventCallback {
  cl_int on_status;
  void(CL_CALLBACK* notify)(cl_event, cl_int, void*);
  void* user_data;
};

// One command of a queue. Its event is completed (and timed) when it has run.
struct Command {
  cl_event event = nullptr;
  std::vector<cl_event> waits;  // retained until the command has run
  // A kernel launch (with the program it belongs to) or host work on buffers.
  std::shared_ptr<BuiltProgram> program;
  std::optional<KernelLaunch> launch;
  std::function<void()> host_action;
  uint64_t bytes_to_device = 0, bytes_from_device = 0;  // what the host action moves over PCIe
  std::vector<cl_mem> retained;                         // held (hold_mem) until it has run
  std::map<cl_mem, std::string> host_pipes;             // a launch's: the parameter of each
  uint64_t sequence = 0;                                // the session's count when submitted
  // A marker or barrier: no work; with `waits_for_earlier` it waits for every earlier command of
  // its queue, with `holds_later` every later one waits for it (what matters out of order).
  bool barrier = false;
  bool waits_for_earlier = false, holds_later = false;
};

class DeviceSession {
 public:
  DeviceSession(DeviceKind kind, std::string context_name);
  ~DeviceSession();  // runs what is left, then prints the report (the model device)

  // Runs the command at once when nothing before it is pending, else keeps it for later.
  void submit(int queue, Command command);
  // Runs commands until `done()` holds (clFinish: the queue's events have completed; a
  // blocking call: its own). When nothing that can run is left before that, the program has
  // deadlocked: with `must` it ends with the report, else this returns false (an event's
  // status asked while it waits for a user event).
  bool run_until(const std::function<bool()>& done, bool must = true);
  bool step();  // runs what can run now; false if nothing could
  [[noreturn]] void end_program(const std::string& what, const std::string& report, int status);
  // A fresh queue number (each out-of-order command gets one: it waits only for its wait list).
  int new_queue() { return next_queue_++; }
  void finish_report();  // once: prints (and writes $THREEFOLD_REPORT) what the device did

  // The host pipe calls (host_pipe_api.cpp). A call on a pipe whose kernel is enqueued starts
  // that kernel's run live: its kernels run on a thread of their own while the host calls,
  // until the host waits for anything else (then the host takes no further part in the run). A
  // call fails only when the kernels can go no further without the host; a host that fails
  // `stuck_host_pipe_calls` times in a row while they cannot is deadlocked with them: the
  // program ends with the report.
  static constexpr int stuck_host_pipe_calls = 1000;
  bool uses_host_pipe(cl_mem pipe) const;
  cl_int host_pipe_call(cl_mem pipe, std::span<std::byte> value, bool write);

 private:
  // The leading kernels of every queue that can start now, all of one program.
  struct Batch {
    std::shared_ptr<BuiltProgram> program;
    std::vector<std::pair<int, Command>> commands;  // with their queues
  };
  // A batch running on its own thread while the host calls its host pipes.
  struct LiveBatch {
    Batch batch;
    std::unique_ptr<KernelBackend> backend;
    LiveHostPipes* pipes = nullptr;
    std::map<cl_mem, std::string> streams;  // each host pipe's stream (its parameter)
    std::set<int> queues;                   // the queues its kernels came from (busy until it ends)
    std::thread thread;
    BackendResult result;
    std::exception_ptr error;
    uint64_t wall_start = 0;
    int stuck_calls = 0;
  };
  int unstarted_calls_ = 0;  // host pipe calls in a row whose kernel could not start
  bool ready(const Command& command) const;
  bool failed(const Command& command) const;  // a wait has a negative status
  void fail(Command& command);
  bool idle() const;
  void run_host_command(Command& command);
  bool run_ready_host_commands();
  Batch take_kernel_batch();
  std::unique_ptr<KernelBackend> make_backend(BuiltProgram& program);
  void launch_batch(KernelBackend& backend, Batch& batch);
  // Runs, as one run of a build, the leading kernels of every queue that can start now.
  bool run_kernel_batch();
  // The run has ended: its events completed and timed, its figures added to the report.
  void account_batch(Batch& batch, const BackendResult& result, uint64_t wall_start);
  [[noreturn]] void end_with(std::exception_ptr error);
  bool start_live_batch(cl_mem pipe);  // false: no batch holding it can start now
  void start_live(Batch batch);
  void finish_live_batch();
  void end_live_run();  // finish_live_batch from outside a step (another session's run)
  void complete(Command& command, uint64_t start_ns, uint64_t end_ns, cl_int status = CL_COMPLETE);
  void settle();  // the deferred callbacks and releases, once the session is consistent
  uint64_t wall_ns() const;

  DeviceKind kind_;
  std::string context_name_;
  std::map<int, std::deque<Command>> pending_;
  std::unique_ptr<LiveBatch> live_;
  int next_queue_ = 1 << 20;
  uint64_t submitted_ = 0;
  bool reported_ = false;
  bool busy_ = false;           // inside a step: releases and callbacks wait (settle)
  bool report_wanted_ = false;  // the context ended during a step
  std::vector<cl_event> released_;
  std::vector<std::pair<cl_event, EventCallback>> notifications_;
  std::chrono::steady_clock::time_point created_ = std::chrono::steady_clock::now();

  // The model device's board and timeline.
  model::BoardProfile board_;
  double device_ns_ = 0;
  double clock_mhz_ = 0;
  // What the report says.
  uint64_t kernel_runs_ = 0, kernel_launches_ = 0, transfers_ = 0;
  uint64_t bytes_to_device_ = 0, bytes_from_device_ = 0;
  double kernel_ns_ = 0, transfer_ns_ = 0, launch_overhead_ns_ = 0;
  uint64_t kernel_cycles_ = 0;
  std::map<std::string, model::KernelStats> kernel_stats_;
  std::map<std::string, model::ChannelStats> channel_stats_;
  std::vector<std::string> warnings_;
};

}  // namespace threefold::platform
