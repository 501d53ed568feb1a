#pragma once
// Progress of a long run on stderr, only when stderr is a terminal (a log or a pipe gets none):
// what is done, its rate and, when the total is known, the time left. At most 4 updates a second.
#include <chrono>
#include <cstdint>
#include <string>

namespace threefold::cli {

class ProgressLine {
 public:
  // `unit`: what is counted ("events"); total 0 when not known.
  explicit ProgressLine(std::string unit, uint64_t total = 0);
  ~ProgressLine() { clear(); }
  void update(uint64_t done);
  void set_total(uint64_t total) { total_ = total; }
  // With what is being done now ("channels on model"): shown at once when it changes.
  void update(uint64_t done, const std::string& doing);
  void clear();

 private:
  std::string unit_;
  uint64_t total_;
  bool on_terminal_;
  bool shown_ = false;
  std::string doing_;
  std::chrono::steady_clock::time_point start_, last_;
};

// The process's maximum resident set so far (getrusage), in MiB.
double peak_resident_mib();

}  // namespace threefold::cli
