#include "cli/progress_line.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include "cli/cli_support.hpp"

namespace threefold::cli {

ProgressLine::ProgressLine(std::string unit, uint64_t total)
    : unit_(std::move(unit)),
      total_(total),
      on_terminal_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressLine::update(uint64_t done, const std::string& doing) {
  if (!on_terminal_) return;
  if (doing != doing_) {
    doing_ = doing;
    last_ = {};  // show the new step at once
  }
  update(done);
}

void ProgressLine::update(uint64_t done) {
  if (!on_terminal_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed_s > 0 ? double(done) / elapsed_s : 0;
  std::string line = fmt::format("{} {}", with_commas(done), unit_);
  if (total_ > 0) {
    line +=
        fmt::format(" of {} ({:.0f}%)", with_commas(total_), 100.0 * double(done) / double(total_));
    if (rate > 0 && done < total_)
      line += fmt::format(", {:.0f} s left", double(total_ - done) / rate);
  }
  line += rate >= 10 ? fmt::format(", {} {}/s", with_commas(uint64_t(rate)), unit_)
                     : fmt::format(", {:.2f} {}/s", rate, unit_);
  if (!doing_.empty()) line += ": " + doing_;
  if (line.size() > 78) line.resize(78);
  fmt::print(stderr, "\r{:<78}", line);
  shown_ = true;
}

void ProgressLine::clear() {
  if (!shown_) return;
  fmt::print(stderr, "\r{:78}\r", "");
  shown_ = false;
}

double peak_resident_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

}  // namespace threefold::cli
