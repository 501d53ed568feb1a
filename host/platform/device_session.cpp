#include "platform/device_session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "golden/sdk_golden_backend.hpp"
#include "model_cycle/sdk_model_backend.hpp"
#include "model_cycle/timing_report.hpp"
#include "native/sdk_native_build.hpp"
#include "platform/cl_objects.hpp"
#include "platform/platform_settings.hpp"
#include "runtime/thread_runtime.hpp"

namespace threefold::platform {
namespace {

// The builds keep process-wide state (the bounds checker's buffers, one active runtime, one
// SystemC kernel): one run of kernels at a time, whatever the contexts.
std::mutex& run_mutex() {
  static std::mutex mutex;
  return mutex;
}

// The session whose run is live (host pipes), if any: it holds run_mutex and the builds'
// process-wide state until the host takes no further part, so every other run ends it first.
DeviceSession* live_session = nullptr;

// Exit statuses as threefold's commands use them (README).
constexpr int error_status = 1, deadlock_status = 4, timeout_status = 5;

// The golden device's time limit for one run of kernels ($THREEFOLD_TIMEOUT_S).
std::chrono::milliseconds golden_timeout() {
  return std::chrono::milliseconds(int64_t(settings().golden_timeout_s * 1000));
}

}  // namespace

BuiltProgram::BuiltProgram(model::SdkSource source, model::SdkProgram program)
    : source_(std::move(source)), program_(std::move(program)) {}

std::shared_ptr<const model::SdkNative> BuiltProgram::native(DeviceKind kind) {
  std::lock_guard lock(mutex_);
  auto& native = natives_[kind];
  if (!native)
    native = std::make_shared<model::SdkNative>(model::build_sdk_native(
        source_, kind == DeviceKind::golden ? model::SdkBuild::golden : model::SdkBuild::timed));
  return native;
}

DeviceSession::DeviceSession(DeviceKind kind, std::string context_name)
    : kind_(kind), context_name_(std::move(context_name)) {
  if (kind_ == DeviceKind::model) board_ = settings().board;
}

DeviceSession::~DeviceSession() { finish_report(); }

uint64_t DeviceSession::wall_ns() const {
  return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::steady_clock::now() - created_)
                      .count());
}

bool DeviceSession::ready(const Command& command) const {
  for (cl_event e : command.waits)
    if (e->status != CL_COMPLETE) return false;
  return true;
}

bool DeviceSession::failed(const Command& command) const {
  for (cl_event e : command.waits)
    if (e->status < 0) return true;
  return false;
}

void DeviceSession::fail(Command& command) {
  // A wait list with a failed event: the command does not run and fails too (OpenCL 1.2, 5.9).
  const uint64_t now = kind_ == DeviceKind::model ? uint64_t(device_ns_) : wall_ns();
  complete(command, now, now, CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST);
}

void DeviceSession::submit(int queue, Command command) {
  command.event->queued_ns = command.event->submit_ns =
      kind_ == DeviceKind::model ? uint64_t(device_ns_) : wall_ns();
  command.event->status = CL_SUBMITTED;
  command.sequence = submitted_++;
  const bool idle = (pending_.find(queue) == pending_.end() || pending_[queue].empty()) &&
                    !(live_ && live_->queues.count(queue));
  if (idle && !command.launch && (ready(command) || failed(command))) {
    busy_ = true;
    if (failed(command))
      fail(command);
    else
      run_host_command(command);
    busy_ = false;
    settle();
    return;
  }
  pending_[queue].push_back(std::move(command));
}

void DeviceSession::run_host_command(Command& command) {
  if (command.barrier) {
    const uint64_t now = kind_ == DeviceKind::model ? uint64_t(device_ns_) : wall_ns();
    complete(command, now, now);
    return;
  }
  if (kind_ == DeviceKind::golden) {
    const uint64_t start = wall_ns();
    if (command.host_action) command.host_action();
    complete(command, start, wall_ns());
    return;
  }
  // The model device: the PCIe transfer's time on the device's timeline.
  const uint64_t bytes = command.bytes_to_device + command.bytes_from_device;
  double duration_ns = 0;
  if (bytes > 0) {
    duration_ns = board_["pcie_latency_us"] * 1e3 +
                  double(bytes) / board_["pcie_bandwidth_gbytes_per_s"];  // 1 GB/s = 1 B/ns
    ++transfers_;
    bytes_to_device_ += command.bytes_to_device;
    bytes_from_device_ += command.bytes_from_device;
    transfer_ns_ += duration_ns;
  }
  if (command.host_action) command.host_action();
  const double start = device_ns_;
  device_ns_ += duration_ns;
  complete(command, uint64_t(start), uint64_t(device_ns_));
}

void DeviceSession::complete(Command& command, uint64_t start_ns, uint64_t end_ns, cl_int status) {
  cl_event event = command.event;
  event->start_ns = start_ns;
  event->end_ns = end_ns;
  if (event->submit_ns > start_ns) event->queued_ns = event->submit_ns = start_ns;
  event->status = status;
  for (cl_mem m : command.retained) drop_mem(m);
  command.retained.clear();
  // Releases and callbacks wait until the session is consistent again (settle): a callback may
  // call into the platform, and a release may end the context.
  for (cl_event e : command.waits) released_.push_back(e);
  command.waits.clear();
  for (const auto& c : event->callbacks) notifications_.push_back({event, c});
  event->callbacks.clear();
  released_.push_back(event);  // the command's own reference
}

void DeviceSession::settle() {
  while (!busy_ && (!notifications_.empty() || !released_.empty())) {
    std::vector<std::pair<cl_event, EventCallback>> notifications;
    notifications.swap(notifications_);
    for (const auto& [event, c] : notifications)
      c.notify(event, event->status < 0 ? event->status : c.on_status, c.user_data);
    std::vector<cl_event> released;
    released.swap(released_);
    for (cl_event e : released) release_event(e);
  }
  if (!busy_ && report_wanted_) {
    report_wanted_ = false;
    finish_report();
  }
}

DeviceSession::Batch DeviceSession::take_kernel_batch() {
  // The leading kernels of each queue whose wait lists have completed, all of one program,
  // taken off their queues (in order) before they run.
  Batch batch;
  for (auto& [queue, commands] : pending_) {
    std::set<cl_event> earlier;  // this queue's kernels already in the batch (run before, in order)
    size_t taken = 0;
    for (Command& c : commands) {
      if (!c.launch) break;
      const bool waits_done = std::all_of(c.waits.begin(), c.waits.end(), [&](cl_event e) {
        return e->status == CL_COMPLETE || earlier.count(e);
      });
      if (!waits_done) break;
      if (!batch.program) batch.program = c.program;
      if (c.program != batch.program) break;
      // The golden build runs a launch of several compute units only alone on its queue.
      const model::KernelInfo* info = batch.program->program().kernel(c.launch->kernel);
      const bool several_units = info && info->total_compute_units() > 1;
      if (kind_ == DeviceKind::golden && several_units && taken > 0) break;
      earlier.insert(c.event);
      ++taken;
      if (kind_ == DeviceKind::golden && several_units) break;
    }
    for (size_t i = 0; i < taken; ++i) {
      batch.commands.emplace_back(queue, std::move(commands.front()));
      commands.pop_front();
    }
  }
  return batch;
}

std::unique_ptr<KernelBackend> DeviceSession::make_backend(BuiltProgram& program) {
  if (live_session && live_session != this) live_session->end_live_run();
  const std::shared_ptr<const model::SdkNative> native = program.native(kind_);
  if (kind_ == DeviceKind::golden) return make_sdk_thread_backend(native, golden_timeout());
  SdkModelOptions options;
  options.host_pipe_ns_per_word = board_["host_pipe_ns_per_word"];
  return make_sdk_model_backend(native, options);
}

void DeviceSession::launch_batch(KernelBackend& backend, Batch& batch) {
  // The model device launches a run's kernels one after another in the host's order, each after
  // the board's launch time, as `threefold run --target model` times a host's launches.
  std::vector<uint64_t> order;
  for (const auto& [queue, command] : batch.commands) order.push_back(command.sequence);
  std::sort(order.begin(), order.end());
  for (auto& [queue, command] : batch.commands) {
    command.event->status = CL_RUNNING;
    KernelLaunch launch = *command.launch;
    launch.queue = queue;
    if (kind_ == DeviceKind::model) {
      const auto rank =
          std::lower_bound(order.begin(), order.end(), command.sequence) - order.begin();
      launch.start_delay_us = double(rank + 1) * board_["kernel_launch_us"];
    }
    backend.launch(launch);
  }
}

void DeviceSession::end_with(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const model::DeadlockError& e) {
    end_program("DEADLOCK", e.what(), deadlock_status);
  } catch (const runtime::DeadlockError& e) {
    end_program("DEADLOCK", std::string(e.what()) + "\n", deadlock_status);
  } catch (const model::RunawayError& e) {
    end_program("TIMEOUT", std::string(e.what()) + "\n", timeout_status);
  } catch (const runtime::TimeoutError& e) {
    end_program("TIMEOUT", std::string(e.what()) + "\n", timeout_status);
  } catch (const std::exception& e) {
    end_program("ERROR", std::string(e.what()) + "\n", error_status);
  }
  end_program("ERROR", "an unknown exception\n", error_status);
}

bool DeviceSession::run_kernel_batch() {
  Batch batch = take_kernel_batch();
  if (batch.commands.empty()) return false;
  // Host pipes the host does not call in this run: served as in a live run, without the host
  // (what the kernels leave in them waits for later calls, what they wait for is a deadlock).
  if (std::any_of(batch.commands.begin(), batch.commands.end(),
                  [](const auto& c) { return !c.second.host_pipes.empty(); })) {
    start_live(std::move(batch));
    finish_live_batch();
    return true;
  }
  const uint64_t wall_start = wall_ns();
  BackendResult result;
  try {
    std::unique_ptr<KernelBackend> backend = make_backend(*batch.program);
    launch_batch(*backend, batch);
    std::lock_guard lock(run_mutex());
    result = backend->wait();
  } catch (...) {
    end_with(std::current_exception());
  }
  account_batch(batch, result, wall_start);
  return true;
}

void DeviceSession::account_batch(Batch& batch, const BackendResult& result, uint64_t wall_start) {
  const uint64_t wall_end = wall_ns();
  ++kernel_runs_;
  kernel_launches_ += batch.commands.size();
  for (const std::string& w : result.warnings) warnings_.push_back(w);

  std::vector<std::pair<uint64_t, uint64_t>> spans(batch.commands.size(), {wall_start, wall_end});
  if (kind_ == DeviceKind::model) {
    // The run's cycles count from its start: the first kernel starts one launch time in, the
    // others a launch time after each other (launch_batch), overlapping the kernels before.
    clock_mhz_ = result.clock_mhz;
    const double start_ns = device_ns_;
    const double ns_per_cycle = 1e3 / result.clock_mhz;
    for (size_t i = 0; i < batch.commands.size() && i < result.launch_spans.size(); ++i)
      spans[i] = {uint64_t(start_ns + double(result.launch_spans[i].start_cycle) * ns_per_cycle),
                  uint64_t(start_ns + double(result.launch_spans[i].end_cycle) * ns_per_cycle)};
    // The report's kernel time is the time some kernel of the run ran (the union of their
    // spans); the rest of the run is launch overhead.
    std::vector<BackendResult::LaunchSpan> by_start = result.launch_spans;
    std::sort(by_start.begin(), by_start.end(),
              [](const auto& a, const auto& b) { return a.start_cycle < b.start_cycle; });
    uint64_t busy_cycles = 0, covered_to = 0;
    for (const BackendResult::LaunchSpan& span : by_start) {
      const uint64_t from = std::max(span.start_cycle, covered_to);
      if (span.end_cycle > from) busy_cycles += span.end_cycle - from;
      covered_to = std::max(covered_to, span.end_cycle);
    }
    const double run_ns = double(result.cycles) * ns_per_cycle;
    const double busy_ns = std::min(run_ns, double(busy_cycles) * ns_per_cycle);
    kernel_ns_ += busy_ns;
    launch_overhead_ns_ += run_ns - busy_ns;
    kernel_cycles_ += result.cycles;
    device_ns_ = start_ns + run_ns;
    for (const model::KernelStats& k : result.kernel_stats) {
      model::KernelStats& total = kernel_stats_[k.name];
      total.name = k.name;
      total.invocations += k.invocations;
      total.busy_cycles += k.busy_cycles;
      for (const auto& [channel, cycles] : k.stalled_cycles_by_channel)
        total.stalled_cycles_by_channel[channel] += cycles;
    }
    for (const model::ChannelStats& c : result.channel_stats) {
      model::ChannelStats& total = channel_stats_[c.name];
      total.name = c.name;
      total.depth = c.depth;
      total.writes += c.writes;
      total.reads += c.reads;
      total.max_fill = std::max(total.max_fill, c.max_fill);
    }
  }
  for (size_t i = 0; i < batch.commands.size(); ++i)
    complete(batch.commands[i].second, spans[i].first, spans[i].second);
}

bool DeviceSession::uses_host_pipe(cl_mem pipe) const {
  if (live_ && live_->streams.count(pipe)) return true;
  for (const auto& [queue, commands] : pending_)
    for (const Command& c : commands)
      if (c.host_pipes.count(pipe)) return true;
  return false;
}

bool DeviceSession::start_live_batch(cl_mem pipe) {
  // Whatever must run before the pipe's kernel can start runs first, as a wait would run it.
  for (;;) {
    const bool host_work = run_ready_host_commands();
    Batch batch = take_kernel_batch();
    const bool holds_pipe =
        std::any_of(batch.commands.begin(), batch.commands.end(),
                    [&](const auto& c) { return c.second.host_pipes.count(pipe); });
    if (!holds_pipe) {
      if (batch.commands.empty()) return false;
      // Not yet: the kernels before it run now (their pipes, if any, without the host).
      for (auto it = batch.commands.rbegin(); it != batch.commands.rend(); ++it)
        pending_[it->first].push_front(std::move(it->second));
      if (!run_kernel_batch() && !host_work) return false;
      continue;
    }
    start_live(std::move(batch));
    return true;
  }
}

void DeviceSession::start_live(Batch batch) {
  auto live = std::make_unique<LiveBatch>();
  live->wall_start = wall_ns();
  try {
    live->backend = make_backend(*batch.program);
    for (const auto& [queue, command] : batch.commands) {
      live->queues.insert(queue);
      for (const auto& [mem, name] : command.host_pipes) {
        live->streams[mem] = name;
        HostStream stream;
        stream.name = name;
        stream.host_writes = mem->flags & CL_MEM_HOST_WRITE_ONLY;
        stream.value_bytes = int(mem->pipe->packet_bytes);
        stream.live = true;
        stream.depth = int(mem->pipe->max_packets);
        live->backend->bind_stream(stream);
      }
    }
    launch_batch(*live->backend, batch);
    live->pipes = live->backend->live_host_pipes();
    if (!live->pipes) throw std::logic_error("the build serves no live host pipes");
  } catch (...) {
    end_with(std::current_exception());
  }
  live->batch = std::move(batch);
  LiveBatch* l = live.get();
  l->thread = std::thread([l] {
    std::lock_guard lock(run_mutex());
    try {
      l->result = l->backend->wait();
    } catch (...) {
      l->error = std::current_exception();
    }
  });
  live_ = std::move(live);
  live_session = this;
  // What the host wrote before the kernel ran goes first (it fits: the pipe holds as many).
  for (const auto& [mem, name] : live_->streams)
    for (; !mem->pipe->early.empty(); mem->pipe->early.pop_front())
      live_->pipes->write(name, mem->pipe->early.front());
}

void DeviceSession::end_live_run() {
  const bool was_busy = std::exchange(busy_, true);
  finish_live_batch();
  busy_ = was_busy;
  settle();
}

void DeviceSession::finish_live_batch() {
  std::unique_ptr<LiveBatch> live = std::move(live_);
  live_session = nullptr;
  live->pipes->detach();
  live->thread.join();
  if (live->error) end_with(live->error);
  // What the host did not read stays in its pipe for a later call.
  for (const auto& [mem, name] : live->streams) {
    const auto out = live->result.stream_outputs.find(name);
    if (out == live->result.stream_outputs.end() || !mem->pipe) continue;
    const size_t bytes = mem->pipe->packet_bytes;
    for (size_t at = 0; at + bytes <= out->second.size(); at += bytes)
      mem->pipe->left.emplace_back(out->second.begin() + std::ptrdiff_t(at),
                                   out->second.begin() + std::ptrdiff_t(at + bytes));
  }
  account_batch(live->batch, live->result, live->wall_start);
}

cl_int DeviceSession::host_pipe_call(cl_mem pipe, std::span<std::byte> value, bool write) {
  if (live_ && !live_->streams.count(pipe)) end_live_run();  // another run's: over for the host
  if (!live_) {
    busy_ = true;
    const bool started = start_live_batch(pipe);
    busy_ = false;
    settle();
    if (!started) {
      // Its kernel waits for events that have not completed: the SDK's runtime keeps what fits
      // of the host's writes meanwhile and fails the rest, and every read.
      if (write && pipe->pipe->early.size() < pipe->pipe->max_packets) {
        pipe->pipe->early.emplace_back(value.begin(), value.end());
        return CL_SUCCESS;
      }
      if (++unstarted_calls_ >= stuck_host_pipe_calls)
        end_program("DEADLOCK",
                    fmt::format("the host {} host pipe {} in vain {} times in a row while the "
                                "kernel bound to it cannot start: it waits for events that "
                                "have not completed\n",
                                write ? "writes" : "reads", pipe->pipe->stream_name,
                                unstarted_calls_),
                    deadlock_status);
      return write ? CL_PIPE_FULL : CL_PIPE_EMPTY;
    }
  }
  unstarted_calls_ = 0;
  LiveBatch& live = *live_;
  const std::string& stream = live.streams.at(pipe);
  using Call = LiveHostPipes::Call;
  const Call call = write ? live.pipes->write(stream, value) : live.pipes->read(stream, value);
  if (call != Call::stuck) live.stuck_calls = 0;  // the kernels are not waiting for the host
  if (call == Call::done) return CL_SUCCESS;
  if (call == Call::stuck && ++live.stuck_calls >= stuck_host_pipe_calls) {
    live.pipes->give_up(stream, write);
    busy_ = true;
    finish_live_batch();  // ends the program with the deadlock report
    end_program("DEADLOCK",
                fmt::format("the host {} host pipe {} in vain while every kernel waits\n",
                            write ? "writes" : "reads", stream),
                deadlock_status);
  }
  return write ? CL_PIPE_FULL : CL_PIPE_EMPTY;
}

bool DeviceSession::run_ready_host_commands() {
  bool progress = false;
  for (auto& [queue, commands] : pending_)
    while (!commands.empty() &&
           (failed(commands.front()) || (!commands.front().launch && ready(commands.front())))) {
      Command command = std::move(commands.front());
      commands.pop_front();
      if (failed(command))
        fail(command);
      else
        run_host_command(command);
      progress = true;
    }
  return progress;
}

bool DeviceSession::step() {
  busy_ = true;
  bool progress = false;
  // The host waits for something: it takes no further part in a live run, which ends now.
  if (live_) {
    finish_live_batch();
    progress = true;
  }
  if (run_ready_host_commands()) progress = true;
  if (run_kernel_batch()) progress = true;
  // An out-of-order queue's commands each had a queue of their own.
  std::erase_if(pending_, [](const auto& queue) { return queue.second.empty(); });
  busy_ = false;
  settle();
  return progress;
}

bool DeviceSession::idle() const {
  return !live_ && std::all_of(pending_.begin(), pending_.end(),
                               [](const auto& queue) { return queue.second.empty(); });
}

bool DeviceSession::run_until(const std::function<bool()>& done, bool must) {
  while (!done()) {
    if (step()) continue;
    if (!must) return false;
    end_program("DEADLOCK",
                "the host waits for commands that wait for events that never complete (a user "
                "event never set, or wait lists that close a cycle)\n",
                deadlock_status);
  }
  return true;
}

void DeviceSession::end_program(const std::string& what, const std::string& report, int status) {
  std::fflush(stdout);
  fmt::print(stderr, "threefold platform ({} device): {} in the kernels of {}\n{}",
             kind_ == DeviceKind::golden ? "golden" : "model", what, context_name_, report);
  if (const std::string& path = settings().report_path; !path.empty()) {
    nlohmann::json json = {{"device", kind_ == DeviceKind::golden ? "golden" : "model"},
                           {"ending", what},
                           {"report", report}};
    std::ofstream(path) << json.dump(2) << "\n";
  }
  std::fflush(stderr);
  std::_Exit(status);  // kernel threads that cannot move cannot be joined
}

void DeviceSession::finish_report() {
  if (reported_) return;
  if (busy_) {  // asked from inside a step (the context's last release): once it has settled
    report_wanted_ = true;
    return;
  }
  reported_ = true;
  // What the host left pending still runs (a real device would finish it), unless it waits for
  // a user event nobody sets.
  run_until([this] { return idle(); }, false);
  if (kind_ != DeviceKind::model || kernel_runs_ + transfers_ == 0) return;
  model::TimingReport timing;
  timing.design = context_name_;
  timing.board = board_.name;
  timing.clock_mhz = clock_mhz_;
  timing.total_cycles = kernel_cycles_;
  for (auto& [name, k] : kernel_stats_)
    if (k.invocations > 0) timing.kernels.push_back(k);  // not the program's idle kernels
  for (auto& [name, c] : channel_stats_) timing.channels.push_back(c);
  timing.warnings = warnings_;

  std::string text = fmt::format(
      "threefold platform: the model device ({}, kernels at {:.1f} MHz) ran {} kernel launch{} in "
      "{} run{} and {} transfer{} ({} bytes to the device, {} from it)\n"
      "  modelled device time  {:.3f} us: kernels {:.3f} us, launch overhead {:.3f} us, PCIe "
      "{:.3f} us\n",
      board_.name, clock_mhz_, kernel_launches_, kernel_launches_ == 1 ? "" : "es", kernel_runs_,
      kernel_runs_ == 1 ? "" : "s", transfers_, transfers_ == 1 ? "" : "s", bytes_to_device_,
      bytes_from_device_, device_ns_ / 1e3, kernel_ns_ / 1e3, launch_overhead_ns_ / 1e3,
      transfer_ns_ / 1e3);
  for (const model::KernelStats& k : timing.kernels)
    text += fmt::format("  kernel {:<20} {} invocation{}, busy {} cycles, stalled {} cycles\n",
                        k.name, k.invocations, k.invocations == 1 ? "" : "s", k.busy_cycles,
                        k.stalled_cycles());
  for (const model::ChannelStats& c : timing.channels)
    text += fmt::format("  channel {:<19} depth {}, {} writes, max fill {}\n", c.name, c.depth,
                        c.writes, c.max_fill);
  for (const std::string& w : warnings_) text += fmt::format("  warning: {}\n", w);
  if (!settings().quiet) {
    std::fflush(stdout);
    fmt::print(stderr, "{}", text);
  }
  if (const std::string& path = settings().report_path; !path.empty()) {
    nlohmann::json json = model::timing_report_json(timing);
    for (const char* stream_figure :
         {"display_rate_ev_per_s", "kernel_event_rate_ev_per_s", "input_events", "device_events",
          "disparity_events", "timeline", "estimated_fmax_mhz"})
      json.erase(stream_figure);
    json["device"] = "model";
    json["ending"] = "finished";
    json["modelled_device_us"] = device_ns_ / 1e3;
    json["kernel_us"] = kernel_ns_ / 1e3;
    json["launch_overhead_us"] = launch_overhead_ns_ / 1e3;
    json["pcie_us"] = transfer_ns_ / 1e3;
    json["kernel_launches"] = kernel_launches_;
    json["kernel_runs"] = kernel_runs_;
    json["transfers"] = transfers_;
    json["bytes_to_device"] = bytes_to_device_;
    json["bytes_from_device"] = bytes_from_device_;
    std::ofstream(path) << json.dump(2) << "\n";
  }
}

}  // namespace threefold::platform
