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
  const bool idle = pending_.find(queue) == pending_.end() || pending_[queue].empty();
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

bool DeviceSession::run_kernel_batch() {
  // The leading kernels of each queue whose wait lists have completed, all of one program,
  // taken off their queues (in order) before they run.
  std::shared_ptr<BuiltProgram> program;
  std::vector<std::pair<int, Command>> batch;
  for (auto& [queue, commands] : pending_) {
    std::set<cl_event> earlier;  // this queue's kernels already in the batch (run before, in order)
    size_t taken = 0;
    for (Command& c : commands) {
      if (!c.launch) break;
      const bool waits_done = std::all_of(c.waits.begin(), c.waits.end(), [&](cl_event e) {
        return e->status == CL_COMPLETE || earlier.count(e);
      });
      if (!waits_done) break;
      if (!program) program = c.program;
      if (c.program != program) break;
      // The golden build runs a launch of several compute units only alone on its queue.
      const model::KernelInfo* info = program->program().kernel(c.launch->kernel);
      const bool several_units = info && info->total_compute_units() > 1;
      if (kind_ == DeviceKind::golden && several_units && taken > 0) break;
      earlier.insert(c.event);
      ++taken;
      if (kind_ == DeviceKind::golden && several_units) break;
    }
    for (size_t i = 0; i < taken; ++i) {
      batch.emplace_back(queue, std::move(commands.front()));
      commands.pop_front();
    }
  }
  if (batch.empty()) return false;

  const uint64_t wall_start = wall_ns();
  BackendResult result;
  try {
    std::unique_ptr<KernelBackend> backend;
    const std::shared_ptr<const model::SdkNative> native = program->native(kind_);
    if (kind_ == DeviceKind::golden) {
      backend = make_sdk_thread_backend(native, golden_timeout());
    } else {
      SdkModelOptions options;
      options.host_pipe_ns_per_word = board_["host_pipe_ns_per_word"];
      backend = make_sdk_model_backend(native, options);
    }
    for (auto& [queue, command] : batch) {
      command.event->status = CL_RUNNING;
      KernelLaunch launch = *command.launch;
      launch.queue = queue;
      backend->launch(launch);
    }
    std::lock_guard lock(run_mutex());
    result = backend->wait();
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
  const uint64_t wall_end = wall_ns();
  ++kernel_runs_;
  kernel_launches_ += batch.size();
  for (const std::string& w : result.warnings) warnings_.push_back(w);

  std::vector<std::pair<uint64_t, uint64_t>> spans(batch.size(), {wall_start, wall_end});
  if (kind_ == DeviceKind::model) {
    clock_mhz_ = result.clock_mhz;
    const double launch_ns = board_["kernel_launch_us"] * 1e3;
    const double start_ns = device_ns_ + launch_ns;
    const double ns_per_cycle = 1e3 / result.clock_mhz;
    for (size_t i = 0; i < batch.size() && i < result.launch_spans.size(); ++i)
      spans[i] = {uint64_t(start_ns + double(result.launch_spans[i].start_cycle) * ns_per_cycle),
                  uint64_t(start_ns + double(result.launch_spans[i].end_cycle) * ns_per_cycle)};
    launch_overhead_ns_ += launch_ns;
    kernel_ns_ += double(result.cycles) * ns_per_cycle;
    kernel_cycles_ += result.cycles;
    device_ns_ = start_ns + double(result.cycles) * ns_per_cycle;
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
  for (size_t i = 0; i < batch.size(); ++i)
    complete(batch[i].second, spans[i].first, spans[i].second);
  return true;
}

bool DeviceSession::step() {
  busy_ = true;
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
  if (run_kernel_batch()) progress = true;
  // An out-of-order queue's commands each had a queue of their own.
  std::erase_if(pending_, [](const auto& queue) { return queue.second.empty(); });
  busy_ = false;
  settle();
  return progress;
}

bool DeviceSession::idle() const {
  return std::all_of(pending_.begin(), pending_.end(),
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
