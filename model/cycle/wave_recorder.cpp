#include "cycle/wave_recorder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

namespace threefold::model {
namespace {

// VCD identifiers: printable ASCII from '!' to '~', base 94.
std::string vcd_id(int index) {
  std::string id;
  do {
    id.push_back(char('!' + index % 94));
    index /= 94;
  } while (index > 0);
  return id;
}

std::string binary(uint64_t value, int width) {
  std::string bits;
  for (int b = width - 1; b >= 0; --b) bits.push_back((value >> b) & 1 ? '1' : '0');
  const size_t first = bits.find('1');
  return first == std::string::npos ? "0" : bits.substr(first);
}

}  // namespace

int WaveRecorder::add_signal(const std::string& scope, const std::string& name, int width_bits) {
  signals_.push_back({scope, name, width_bits});
  return int(signals_.size() - 1);
}

void WaveRecorder::change(int signal, uint64_t time_ps, uint64_t value) {
  Signal& s = signals_[size_t(signal)];
  if (s.last_value == value) return;
  s.last_value = value;
  changes_.push_back({time_ps, signal, value});
}

void WaveRecorder::write_vcd(const std::filesystem::path& path, const std::string& comment) const {
  std::unique_ptr<FILE, int (*)(FILE*)> out(std::fopen(path.c_str(), "w"), std::fclose);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
  FILE* f = out.get();
  fmt::print(f, "$comment {} $end\n$timescale 1ps $end\n", comment);
  // Scopes as a tree: signals grouped by their dotted scope path.
  std::map<std::string, std::vector<int>> by_scope;
  for (size_t i = 0; i < signals_.size(); ++i) by_scope[signals_[i].scope].push_back(int(i));
  fmt::print(f, "$scope module model $end\n");
  std::vector<std::string> open;
  for (const auto& [scope, ids] : by_scope) {
    std::vector<std::string> parts;
    for (size_t start = 0; start <= scope.size();) {
      const size_t dot = std::min(scope.find('.', start), scope.size());
      parts.push_back(scope.substr(start, dot - start));
      start = dot + 1;
    }
    size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    for (size_t k = open.size(); k > common; --k) fmt::print(f, "$upscope $end\n");
    for (size_t k = common; k < parts.size(); ++k)
      fmt::print(f, "$scope module {} $end\n", parts[k]);
    open = parts;
    for (int id : ids)
      fmt::print(f, "$var wire {} {} {} $end\n", signals_[size_t(id)].width_bits, vcd_id(id),
                 signals_[size_t(id)].name);
  }
  for (size_t k = open.size(); k > 0; --k) fmt::print(f, "$upscope $end\n");
  fmt::print(f, "$upscope $end\n$enddefinitions $end\n");

  std::vector<Change> sorted = changes_;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Change& a, const Change& b) { return a.time_ps < b.time_ps; });
  fmt::print(f, "#0\n$dumpvars\n");
  for (size_t i = 0; i < signals_.size(); ++i) fmt::print(f, "b0 {}\n", vcd_id(int(i)));
  fmt::print(f, "$end\n");
  uint64_t time = 0;
  for (const Change& c : sorted) {
    if (c.time_ps != time) {
      time = c.time_ps;
      fmt::print(f, "#{}\n", time);
    }
    fmt::print(f, "b{} {}\n", binary(c.value, signals_[size_t(c.signal)].width_bits),
               vcd_id(c.signal));
  }
}

void WaveRecorder::write_gtkw(const std::filesystem::path& path,
                              const std::string& dumpfile) const {
  std::unique_ptr<FILE, int (*)(FILE*)> out(std::fopen(path.c_str(), "w"), std::fclose);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
  FILE* f = out.get();
  fmt::print(f, "[*] threefold cycle model\n[dumpfile] \"{}\"\n[timestart] 0\n[size] 1600 900\n",
             dumpfile);
  fmt::print(f, "[sst_width] 260\n[signals_width] 320\n[sst_expanded] 1\n");
  auto full_name = [](const Signal& s) {
    return fmt::format("model.{}.{}{}", s.scope, s.name,
                       s.width_bits > 1 ? fmt::format("[{}:0]", s.width_bits - 1) : "");
  };
  // Comment traces (@200) label the groups; @24 shows values in decimal.
  const std::pair<const char*, const char*> groups[] = {
      {"kernels.", "kernels: state 0 idle, 1 running, 2 stalled on a read, 3 stalled on a write"},
      {"channels.", "channels: fill level"},
      {"host", "host: counters"}};
  for (const auto& [prefix, title] : groups) {
    fmt::print(f, "@200\n-{}\n@24\n", title);
    for (const Signal& s : signals_)
      if (s.scope.rfind(prefix, 0) == 0) fmt::print(f, "{}\n", full_name(s));
  }
}

}  // namespace threefold::model
