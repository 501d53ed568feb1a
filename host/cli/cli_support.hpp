#pragma once
// Options and helpers every subcommand that reads event files shares.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <utility>
#include <vector>

#include "io/event_reader.hpp"
#include "io/read_options.hpp"

namespace threefold::cli {

// Adds --skip-bad, --sensor, --dat-layout, --time-unit, --one-based, --polarity, --left-camera.
void add_read_options(CLI::App& command, ReadOptions& options);

// "1234567" -> "1,234,567"
std::string with_commas(uint64_t value);
// 12.3 Mev/s, 450.0 kev/s, 50 ev/s
std::string format_rate(double events_per_s);

inline constexpr int deadlock_exit_status = 4;

// Writes `json` indented, creating the folder; throws with the path on failure.
void write_json_file(const std::filesystem::path& path, const nlohmann::json& json);
// The GTKWave save file written beside a waveform: waves.vcd -> waves.gtkw.
std::filesystem::path gtkw_path(const std::filesystem::path& waves);

// The files a command has created: removed again unless commit() is reached, so a command that
// fails half-way never leaves a file that looks complete. Add a file only once this command has
// created it (never an input).
class CreatedFiles {
 public:
  CreatedFiles() = default;
  CreatedFiles(const CreatedFiles&) = delete;
  CreatedFiles& operator=(const CreatedFiles&) = delete;
  ~CreatedFiles();
  void add(std::filesystem::path path) { paths_.push_back(std::move(path)); }
  void commit() { paths_.clear(); }

 private:
  std::vector<std::filesystem::path> paths_;
};

// --sensor's "WIDTHxHEIGHT"; CLI::ValidationError otherwise.
std::pair<int, int> parse_sensor_size(const std::string& text);

// "10ms", "500us", "0.01s" (a bare number is microseconds) as whole microseconds, at least 1;
// CLI::ValidationError naming `option` otherwise.
int64_t parse_duration_us(const std::string& text, const char* option);

// Prints to stderr what reading a file had to change or skip: times rounded to whole
// microseconds (a likely wrong --time-unit), skipped records.
void report_reading(const ReadSummary& read);
void report_reading(const std::vector<ReadSummary>& reads);

}  // namespace threefold::cli
