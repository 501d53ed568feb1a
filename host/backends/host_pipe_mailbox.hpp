#pragma once
// The host program's live host pipe calls handed, one at a time, to a simulation that runs on
// another thread: the host's thread posts a call and waits for its answer; the simulated host
// thread takes the call (the whole simulation stands still meanwhile, so a run does not depend
// on how the two OS threads are scheduled) and answers it. Closed once the run has ended: every
// call then fails at once.
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cycle/cycle_sim.hpp"

namespace threefold {

class HostPipeMailbox {
 public:
  enum class Kind { write, read, detach, give_up };
  struct Call {
    Kind kind = Kind::read;
    std::string pipe;
    bool write = false;            // give_up: the host's call was a write
    std::vector<std::byte> bytes;  // write: the value; read: its size
  };
  struct Answer {
    model::CycleSim::HostCall call = model::CycleSim::HostCall::stuck;
    std::vector<std::byte> bytes;  // a read's value
  };

  // The host's thread. A closed mailbox answers "stuck" (the run is over).
  Answer call(Call c) {
    std::unique_lock lock(mutex_);
    if (closed_) return {};
    call_ = std::move(c);
    answer_.reset();
    changed_.notify_all();
    changed_.wait(lock, [&] { return answer_.has_value() || closed_; });
    Answer a = answer_ ? std::move(*answer_) : Answer{};
    answer_.reset();
    return a;
  }

  // The simulation's side: the next call (blocks the simulation until the host makes one).
  Call next() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return call_.has_value(); });
    Call c = std::move(*call_);
    call_.reset();
    return c;
  }
  void answer(Answer a) {
    std::lock_guard lock(mutex_);
    answer_ = std::move(a);
    changed_.notify_all();
  }
  void close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    changed_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Call> call_;
  std::optional<Answer> answer_;
  bool closed_ = false;
};

}  // namespace threefold
