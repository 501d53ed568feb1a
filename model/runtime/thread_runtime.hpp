#pragma once
// The channel runtime of the "golden" and "ir" builds of users' kernels. Native kernel code
// (OpenCL C compiled by clang, channel operations lowered by lower_channel_ops_to_runtime) calls
// one C entry point per channel operation:
//
//   extern "C" int tf_rt_channel(int op, void* channel, void* value, int bytes, int site);
//
//   op      0 blocking read, 1 non-blocking read, 2 blocking write, 3 non-blocking write
//   channel the address of the channel element: its identity (declare_channel names it)
//   value   `bytes` (1..64) bytes of payload: reads fill it, writes take it
//   site    index into the site table (set_sites), for reports; -1 or out of range: unknown
//   returns 1 when the operation happened, 0 when a non-blocking one did not (a non-blocking
//           read then zero-fills `value`)
//
// Golden semantics: every channel is an unbounded FIFO, so writes never block and only a
// blocking read of an empty channel waits. Each kernel invocation is a std::thread; autorun
// kernels are re-invoked each time their body returns. wait() ends the run:
//   - normally, when every launched invocation has finished and every autorun thread waits on
//     an empty channel;
//   - with DeadlockError, when every live thread waits on an empty channel while a launched
//     invocation is unfinished;
//   - with TimeoutError, when the optional limit passes first;
//   - rethrowing a kernel's own exception, if one threw.
// Threads still waiting are then ended by an internal exception thrown from their blocked
// channel call, which unwinds the kernel's frames (native modules are built with unwind tables)
// and is caught at the thread's top.
//
// A thread that spins without channel operations cannot be stopped. After a TimeoutError the
// runtime has asked every thread to stop (each one ends at its next channel operation), but
// destroying the runtime joins the threads: if a kernel may spin forever, the process must exit
// (std::_Exit / quick_exit) instead of destroying the runtime.
//
// One runtime is active at a time: its constructor makes it the target of tf_rt_channel.
// Threads the runtime did not launch (the host) may use channels too, e.g. to fill an input
// before launch or drain an output after wait(); but a blocking read by such a thread that
// would wait throws std::logic_error, since nothing accounts for the host in the deadlock
// detection. Host writes concurrent with wait() are not supported for the same reason, unless
// the host attaches (attach_host): it is then a party of the run, which wait() does not end
// while it is attached, and its reads wait for a value or until the kernels are stuck.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

extern "C" int tf_rt_channel(int op, void* channel, void* value, int bytes, int site);

namespace threefold::runtime {

namespace detail {
struct RuntimeChannel;
struct RuntimeThread;
}  // namespace detail

// Numeric values of tf_rt_channel's `op`.
enum class ChannelOpCode : int { read = 0, read_nb = 1, write = 2, write_nb = 3 };

inline constexpr int max_payload_bytes = 64;

// One channel call in the source, for reports. `kernel` is optional: when set, a reader blocked
// on a channel whose writing kernels (sites with a write operation) have all finished says so.
struct Site {
  std::string location;   // "file.cl:14"
  std::string operation;  // "read", "non-blocking write", ...
  std::string channel;    // "ch[2]", or "ch" / "ch[i]" for a non-constant element
  std::string kernel;
};

class DeadlockError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TimeoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ThreadRuntime {
 public:
  // Becomes the active runtime; std::logic_error if another one is.
  ThreadRuntime();
  // Stops and joins every thread (see the note on spinning kernels above).
  ~ThreadRuntime();
  ThreadRuntime(const ThreadRuntime&) = delete;
  ThreadRuntime& operator=(const ThreadRuntime&) = delete;

  // The active runtime, or nullptr.
  static ThreadRuntime* active();
  // The kernel name of the calling thread if the active runtime launched it, else "".
  static std::string current_kernel();

  // Names the channel at `address` (e.g. "ch[2]"); payload_bytes in 1..max_payload_bytes.
  // Declaring an address again with the same name and size is a no-op, otherwise an error.
  void declare_channel(const void* address, std::string name, int payload_bytes);
  void set_sites(std::vector<Site> sites);

  // One invocation of a kernel on a new thread.
  void launch(std::string kernel_name, std::function<void()> body);
  // A thread that calls body again each time it returns, until the run ends.
  void launch_autorun(std::string kernel_name, std::function<void()> body);

  // Ends the run as described above; call once, from the host thread.
  void wait();
  void wait(std::chrono::milliseconds limit);
  // As wait(), but a normal end leaves the autorun threads waiting and the runtime open for
  // more launches (the host waits between launches); deadlock, timeout and failures end the run.
  void settle(std::chrono::milliseconds limit);

  // Channels with data left, in declaration order: "channel x: 3 values left".
  std::vector<std::string> leftover_warnings() const;
  struct Leftover {
    std::string channel;
    size_t values = 0;
  };
  std::vector<Leftover> leftovers() const;
  // The largest number of values each channel held at once.
  std::map<std::string, int> channel_max_fill() const;

  // What tf_rt_channel forwards to.
  int channel(int op, void* address, void* value, int bytes, int site);

  // The host as a party of the run (the OpenCL platform's host pipes): while it is attached, a
  // run whose kernels all wait is not over, since the host may still write. host_read waits for
  // a value of the channel until every live thread waits (nothing will come without the host)
  // and then returns 0, or until `limit` passes (threads that poll never wait) and returns -1.
  // detach_host: the host takes no further part; give_up: it will wait
  // forever in `blocked_call` ("read of host pipe out"), which wait() reports as a deadlock.
  void attach_host();
  int host_read(void* address, void* value, int bytes, std::chrono::milliseconds limit);
  void detach_host();
  void give_up(std::string blocked_call);

 private:
  using Channel = detail::RuntimeChannel;
  using Thread = detail::RuntimeThread;

  void start(std::string kernel_name, std::function<void()> body, bool autorun);
  void thread_main(Thread& self, const std::function<void()>& body);
  void wait_until(std::optional<std::chrono::steady_clock::time_point> deadline,
                  std::chrono::milliseconds limit, bool keep_running);
  void stop_locked();
  void join_all();
  bool settled_locked() const;
  std::string site_location(int site) const;
  std::string blocked_line(const Thread& thread) const;
  std::string writer_note(const Channel& channel) const;
  std::string deadlock_message() const;
  std::string timeout_message(std::chrono::milliseconds limit) const;
  void notify_host_if_settled();

  mutable std::mutex mutex_;
  std::condition_variable host_cv_;  // the host in wait(): woken when the run may have settled

  std::unordered_map<const void*, std::unique_ptr<Channel>> channels_;
  std::vector<Channel*> declaration_order_;
  std::vector<Site> sites_;
  std::vector<std::unique_ptr<Thread>> threads_;  // launch order, for reports
  std::map<std::string, int>
      live_per_kernel_;  // every kernel launched so far, with its live threads

  // live_: threads not yet ended. blocked_: threads waiting on a channel that is empty (a
  // writer takes its readers off this count at once, before they wake, so a value in flight
  // never looks like a deadlock). unfinished_: launched (non-autorun) invocations not ended.
  int live_ = 0;
  int blocked_ = 0;
  int unfinished_ = 0;
  std::exception_ptr failure_;
  bool host_attached_ = false;
  const Channel* host_waiting_on_ = nullptr;  // the channel of a host_read that waits
  std::string host_gave_up_on_;               // give_up's call, for the deadlock report
  bool waited_ = false;
  std::atomic<bool> stopping_{false};  // atomic: autorun loops read it between invocations
};

}  // namespace threefold::runtime
