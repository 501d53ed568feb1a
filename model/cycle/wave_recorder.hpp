#pragma once
// Value changes of the model's signals (channel fills, kernel states, counters), kept in memory
// and written as VCD at the end. SystemC's own sc_trace needs every signal declared before the
// simulation starts; the model's channels and kernels appear while it runs.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace threefold::model {

class WaveRecorder {
 public:
  // `scope`: a dotted path ("channels", "kernels.producer"); returns the signal's id.
  int add_signal(const std::string& scope, const std::string& name, int width_bits);
  void change(int signal, uint64_t time_ps, uint64_t value);
  // Writes every recorded change in time order; the timescale is 1 ps.
  void write_vcd(const std::filesystem::path& path, const std::string& comment) const;
  // A GTKWave save file for that VCD: kernels' states first, then channel fills, then counters.
  // `dumpfile`: the VCD's path as the save file should name it (relative to the save file).
  void write_gtkw(const std::filesystem::path& path, const std::string& dumpfile) const;
  size_t changes() const { return changes_.size(); }

 private:
  struct Signal {
    std::string scope, name;
    int width_bits;
    uint64_t last_value = ~uint64_t(0);
  };
  struct Change {
    uint64_t time_ps;
    int signal;
    uint64_t value;
  };
  std::vector<Signal> signals_;
  std::vector<Change> changes_;
};

}  // namespace threefold::model
