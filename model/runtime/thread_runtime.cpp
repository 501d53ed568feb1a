#include "runtime/thread_runtime.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <limits>
#include <thread>
#include <utility>

namespace threefold::runtime {
namespace detail {

struct RuntimeChannel {
  std::string name;
  int payload_bytes = 0;
  std::deque<unsigned char> data;  // payloads back to back: no 64-byte slot per 4-byte value
  size_t fill = 0;
  size_t max_fill = 0;
  int waiting = 0;  // readers inside a blocking read of this channel
  std::condition_variable readable;
  std::vector<std::string> writers;            // kernels seen writing it, for deadlock reports
  const RuntimeThread* last_writer = nullptr;  // skips the search above on repeated writes
};

struct RuntimeThread {
  std::string kernel;
  bool autorun = false;
  bool ended = false;
  RuntimeChannel* waiting_on = nullptr;
  int waiting_site = -1;
  std::thread thread;
};

// Thrown from a blocked (or any later) channel call once the run ends; caught at the thread's
// top. Not a std::exception, so a kernel's catch (const std::exception&) cannot swallow it.
struct RunStopped {};

}  // namespace detail

namespace {

std::atomic<ThreadRuntime*> active_runtime{nullptr};
// Which runtime launched the calling thread, and its record there.
thread_local ThreadRuntime* tls_runtime = nullptr;
thread_local detail::RuntimeThread* tls_thread = nullptr;

std::string values(size_t n) { return fmt::format("{} value{}", n, n == 1 ? "" : "s"); }

const char* op_name(int op) {
  switch (op) {
    case 0:
      return "read";
    case 1:
      return "non-blocking read";
    case 2:
      return "write";
    case 3:
      return "non-blocking write";
    default:
      return "unknown operation";
  }
}

std::string base_name(const std::string& channel) { return channel.substr(0, channel.find('[')); }

// A site names a channel element if it names it exactly, or names its array without a constant
// index ("ch", "ch[i]"): the compiler could not tell which element, so it may be this one.
bool site_names(const std::string& site_channel, const std::string& channel) {
  if (site_channel == channel) return true;
  if (base_name(site_channel) != base_name(channel)) return false;
  const auto open = site_channel.find('[');
  if (open == std::string::npos) return true;
  return !std::all_of(site_channel.begin() + static_cast<std::ptrdiff_t>(open), site_channel.end(),
                      [](char c) { return c == '[' || c == ']' || (c >= '0' && c <= '9'); });
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

ThreadRuntime::ThreadRuntime() {
  ThreadRuntime* expected = nullptr;
  if (!active_runtime.compare_exchange_strong(expected, this))
    throw std::logic_error("a ThreadRuntime is already active: one run at a time");
}

ThreadRuntime::~ThreadRuntime() {
  {
    std::lock_guard lock(mutex_);
    stop_locked();
  }
  join_all();
  ThreadRuntime* expected = this;
  active_runtime.compare_exchange_strong(expected, nullptr);
}

ThreadRuntime* ThreadRuntime::active() { return active_runtime.load(); }

std::string ThreadRuntime::current_kernel() {
  ThreadRuntime* runtime = active();
  if (runtime == nullptr || tls_runtime != runtime || tls_thread == nullptr) return {};
  return tls_thread->kernel;  // set before the thread started, never changed: no lock needed
}

void ThreadRuntime::declare_channel(const void* address, std::string name, int payload_bytes) {
  if (payload_bytes < 1 || payload_bytes > max_payload_bytes)
    throw std::invalid_argument(fmt::format("channel {}: payload of {} bytes, not 1..{}", name,
                                            payload_bytes, max_payload_bytes));
  std::lock_guard lock(mutex_);
  auto [it, inserted] = channels_.try_emplace(address);
  if (!inserted) {
    if (it->second->name == name && it->second->payload_bytes == payload_bytes) return;
    throw std::invalid_argument(fmt::format("channel {} declared again as {} ({} bytes)",
                                            it->second->name, name, payload_bytes));
  }
  it->second = std::make_unique<Channel>();
  it->second->name = std::move(name);
  it->second->payload_bytes = payload_bytes;
  declaration_order_.push_back(it->second.get());
}

void ThreadRuntime::set_sites(std::vector<Site> sites) {
  std::lock_guard lock(mutex_);
  sites_ = std::move(sites);
}

void ThreadRuntime::launch(std::string kernel_name, std::function<void()> body) {
  start(std::move(kernel_name), std::move(body), false);
}

void ThreadRuntime::launch_autorun(std::string kernel_name, std::function<void()> body) {
  start(std::move(kernel_name), std::move(body), true);
}

void ThreadRuntime::start(std::string kernel_name, std::function<void()> body, bool autorun) {
  std::lock_guard lock(mutex_);
  if (waited_) throw std::logic_error("ThreadRuntime: launch after wait()");
  auto record = std::make_unique<Thread>();
  record->kernel = std::move(kernel_name);
  record->autorun = autorun;
  Thread& self = *record;
  threads_.push_back(std::move(record));
  // Counted before the thread exists, so it is live from wait()'s point of view at once. The
  // thread needs the mutex for its first channel call, which this function holds till it returns.
  ++live_;
  if (!autorun) ++unfinished_;
  ++live_per_kernel_[self.kernel];
  try {
    self.thread = std::thread([this, &self, body = std::move(body)] { thread_main(self, body); });
  } catch (...) {
    --live_;
    if (!autorun) --unfinished_;
    --live_per_kernel_[self.kernel];
    threads_.pop_back();
    throw;
  }
}

void ThreadRuntime::thread_main(Thread& self, const std::function<void()>& body) {
  tls_runtime = this;
  tls_thread = &self;
  try {
    if (self.autorun) {
      while (!stopping_.load()) body();
    } else {
      body();
    }
  } catch (const detail::RunStopped&) {
    // The run ended while this thread waited: the normal way out of a blocked kernel.
  } catch (...) {
    std::lock_guard lock(mutex_);
    if (!failure_) failure_ = std::current_exception();
  }
  tls_runtime = nullptr;
  tls_thread = nullptr;
  std::lock_guard lock(mutex_);
  self.ended = true;
  --live_;
  if (!self.autorun) --unfinished_;
  --live_per_kernel_[self.kernel];
  host_cv_.notify_all();
}

int ThreadRuntime::channel(int op, void* address, void* value, int bytes, int site) {
  Thread* self = tls_runtime == this ? tls_thread : nullptr;
  std::unique_lock lock(mutex_);
  // Kernel threads end at their next channel call once the run ends (e.g. after a timeout);
  // the host may still drain channels afterwards.
  if (self != nullptr && stopping_.load()) throw detail::RunStopped{};

  if (op < 0 || op > 3)
    throw std::invalid_argument(fmt::format("tf_rt_channel: op {} at {}", op, site_location(site)));
  const auto found = channels_.find(address);
  if (found == channels_.end())
    throw std::invalid_argument(fmt::format("{} of undeclared channel {} at {}", op_name(op),
                                            address, site_location(site)));
  Channel& ch = *found->second;
  if (bytes != ch.payload_bytes || value == nullptr)
    throw std::invalid_argument(
        fmt::format("{} of channel {} at {}: {} bytes at {}, the channel carries {}", op_name(op),
                    ch.name, site_location(site), bytes, value, ch.payload_bytes));
  auto* payload = static_cast<unsigned char*>(value);
  const auto size = static_cast<size_t>(bytes);

  if (op == 2 || op == 3) {  // unbounded: a write always happens
    if (ch.fill == 0 && ch.waiting > 0) blocked_ -= ch.waiting;  // they can go on now
    ch.data.insert(ch.data.end(), payload, payload + size);
    ++ch.fill;
    ch.max_fill = std::max(ch.max_fill, ch.fill);
    if (self != nullptr && ch.last_writer != self) {
      ch.last_writer = self;
      if (std::find(ch.writers.begin(), ch.writers.end(), self->kernel) == ch.writers.end())
        ch.writers.push_back(self->kernel);
    }
    if (ch.waiting > 0) ch.readable.notify_one();
    if (host_waiting_on_ == &ch) host_cv_.notify_all();
    return 1;
  }

  if (ch.fill == 0) {
    if (op == 1) {
      std::memset(payload, 0, size);
      return 0;
    }
    if (self == nullptr)
      throw std::logic_error(fmt::format(
          "blocking read of empty channel {} outside a kernel thread would wait forever", ch.name));
    self->waiting_on = &ch;
    self->waiting_site = site;
    ++ch.waiting;
    ++blocked_;
    notify_host_if_settled();
    ch.readable.wait(lock, [&] { return ch.fill > 0 || stopping_.load(); });
    --ch.waiting;
    self->waiting_on = nullptr;
    self->waiting_site = -1;
    if (stopping_.load()) {
      if (ch.fill == 0) --blocked_;
      throw detail::RunStopped{};
    }
  }

  std::copy_n(ch.data.begin(), size, payload);
  ch.data.erase(ch.data.begin(), ch.data.begin() + static_cast<std::ptrdiff_t>(size));
  --ch.fill;
  if (ch.fill == 0 && ch.waiting > 0) {  // the other readers of this channel are blocked again
    blocked_ += ch.waiting;
    notify_host_if_settled();
  }
  return 1;
}

bool ThreadRuntime::settled_locked() const {
  return failure_ != nullptr || (blocked_ == live_ && !host_attached_);
}

void ThreadRuntime::notify_host_if_settled() {
  // Also when only the attached host keeps the run open: its host_read waits for this.
  if (failure_ != nullptr || blocked_ == live_) host_cv_.notify_all();
}

void ThreadRuntime::attach_host() {
  std::lock_guard lock(mutex_);
  host_attached_ = true;
}

int ThreadRuntime::host_read(void* address, void* value, int bytes,
                             std::chrono::milliseconds limit) {
  std::unique_lock lock(mutex_);
  const auto found = channels_.find(address);
  if (found == channels_.end())
    throw std::invalid_argument(fmt::format("host read of undeclared channel {}", address));
  Channel& ch = *found->second;
  host_waiting_on_ = &ch;
  const bool ready = host_cv_.wait_for(lock, limit, [&] {
    return ch.fill > 0 || blocked_ == live_ || failure_ != nullptr || stopping_.load();
  });
  host_waiting_on_ = nullptr;
  lock.unlock();
  const int got = channel(int(ChannelOpCode::read_nb), address, value, bytes, -1);
  return got == 1 ? 1 : ready ? 0 : -1;
}

void ThreadRuntime::detach_host() {
  std::lock_guard lock(mutex_);
  host_attached_ = false;
  host_cv_.notify_all();
}

void ThreadRuntime::give_up(std::string blocked_call) {
  std::lock_guard lock(mutex_);
  host_gave_up_on_ = std::move(blocked_call);
  host_attached_ = false;
  host_cv_.notify_all();
}

void ThreadRuntime::wait() { wait_until(std::nullopt, {}, false); }

void ThreadRuntime::wait(std::chrono::milliseconds limit) {
  wait_until(std::chrono::steady_clock::now() + limit, limit, false);
}

void ThreadRuntime::settle(std::chrono::milliseconds limit) {
  wait_until(std::chrono::steady_clock::now() + limit, limit, true);
}

void ThreadRuntime::wait_until(std::optional<std::chrono::steady_clock::time_point> deadline,
                               std::chrono::milliseconds limit, bool keep_running) {
  std::unique_lock lock(mutex_);
  if (waited_) throw std::logic_error("ThreadRuntime::wait called twice");
  const auto settled = [this] { return settled_locked(); };
  if (deadline) {
    if (!host_cv_.wait_until(lock, *deadline, settled)) {
      waited_ = true;
      // Not joined: a kernel spinning without channel calls would never let go (see header).
      const std::string message = timeout_message(limit);
      stop_locked();
      throw TimeoutError(message);
    }
  } else {
    host_cv_.wait(lock, settled);
  }
  const std::exception_ptr failure = failure_;
  std::string deadlock;
  if (!failure && (unfinished_ > 0 || !host_gave_up_on_.empty()))
    deadlock = deadlock_message();  // before stopping changes it
  if (!deadlock.empty() && !host_gave_up_on_.empty())
    deadlock += fmt::format("\n  host waiting forever for {}", host_gave_up_on_);
  if (keep_running && !failure && deadlock.empty()) return;  // the autorun threads wait on
  waited_ = true;
  stop_locked();
  lock.unlock();
  join_all();
  if (failure) std::rethrow_exception(failure);
  if (!deadlock.empty()) throw DeadlockError(deadlock);
}

void ThreadRuntime::stop_locked() {
  stopping_.store(true);
  host_cv_.notify_all();  // a host_read waiting
  for (Channel* ch : declaration_order_) ch->readable.notify_all();
}

void ThreadRuntime::join_all() {
  // Records are only added by launch, which refuses once wait() began; the destructor runs
  // after wait() or instead of it, on the host thread, so this list does not change meanwhile.
  for (auto& thread : threads_)
    if (thread->thread.joinable()) thread->thread.join();
}

std::string ThreadRuntime::site_location(int site) const {
  if (site >= 0 && static_cast<size_t>(site) < sites_.size())
    return sites_[static_cast<size_t>(site)].location;
  return fmt::format("unknown site {}", site);
}

// Why nobody will write the channel, when the report can tell: its writing kernels, from the
// site table and from the writes seen, have no live thread.
std::string ThreadRuntime::writer_note(const Channel& ch) const {
  std::vector<std::string> writers = ch.writers;
  for (const Site& s : sites_)
    if (!s.kernel.empty() && s.operation.find("write") != std::string::npos &&
        site_names(s.channel, ch.name) &&
        std::find(writers.begin(), writers.end(), s.kernel) == writers.end())
      writers.push_back(s.kernel);
  std::vector<std::string> finished, never_launched;
  for (const auto& writer : writers) {
    const auto it = live_per_kernel_.find(writer);
    if (it == live_per_kernel_.end())
      never_launched.push_back(writer);
    else if (it->second > 0)
      return {};  // a writer is itself among the blocked
    else
      finished.push_back(writer);
  }
  if (!finished.empty())
    return fmt::format(": waiting for a writer that has finished ({})", join(finished));
  if (!never_launched.empty())
    return fmt::format(": waiting for a writer that was never launched ({})", join(never_launched));
  // No writer known: the finished kernels are the suspects.
  for (const auto& [kernel, live] : live_per_kernel_)
    if (live == 0) finished.push_back(kernel);
  if (!finished.empty())
    return fmt::format(": waiting for a writer that has finished or never ran (finished: {})",
                       join(finished));
  return {};
}

std::string ThreadRuntime::blocked_line(const Thread& thread) const {
  const Channel& ch = *thread.waiting_on;
  return fmt::format("\n  {}{} blocked on read of channel {} ({}) at {}", thread.kernel,
                     thread.autorun ? " (autorun)" : "", ch.name, values(ch.fill),
                     site_location(thread.waiting_site));
}

std::string ThreadRuntime::deadlock_message() const {
  std::string message = "deadlock: every live kernel is blocked";
  for (const auto& thread : threads_)
    if (!thread->ended && thread->waiting_on != nullptr)
      message += blocked_line(*thread) + writer_note(*thread->waiting_on);
  return message;
}

std::string ThreadRuntime::timeout_message(std::chrono::milliseconds limit) const {
  std::string message = fmt::format("timeout: kernels still running after {} ms", limit.count());
  for (const auto& thread : threads_) {
    if (thread->ended) continue;
    const bool blocked = thread->waiting_on != nullptr && thread->waiting_on->fill == 0;
    if (blocked && thread->autorun) continue;  // an idle autorun kernel is not what is late
    if (blocked)
      message += blocked_line(*thread);
    else
      message +=
          fmt::format("\n  {}{} (running)", thread->kernel, thread->autorun ? " (autorun)" : "");
  }
  return message;
}

std::vector<ThreadRuntime::Leftover> ThreadRuntime::leftovers() const {
  std::lock_guard lock(mutex_);
  std::vector<Leftover> left;
  for (const Channel* ch : declaration_order_)
    if (ch->fill > 0) left.push_back({ch->name, ch->fill});
  return left;
}

std::vector<std::string> ThreadRuntime::leftover_warnings() const {
  std::vector<std::string> warnings;
  for (const Leftover& l : leftovers())
    warnings.push_back(fmt::format("channel {}: {} left", l.channel, values(l.values)));
  return warnings;
}

std::map<std::string, int> ThreadRuntime::channel_max_fill() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, int> fills;
  for (const Channel* ch : declaration_order_)
    fills[ch->name] = static_cast<int>(
        std::min<size_t>(ch->max_fill, static_cast<size_t>(std::numeric_limits<int>::max())));
  return fills;
}

}  // namespace threefold::runtime

// The one entry point of native kernel code. Exceptions pass through it on purpose: they end a
// kernel (RunStopped) or report a misuse; native modules are compiled with unwind tables.
extern "C" int tf_rt_channel(int op, void* channel, void* value, int bytes, int site) {
  threefold::runtime::ThreadRuntime* runtime = threefold::runtime::ThreadRuntime::active();
  if (runtime == nullptr) throw std::logic_error("tf_rt_channel: no active ThreadRuntime");
  return runtime->channel(op, channel, value, bytes, site);
}
