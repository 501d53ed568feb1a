#include "cli/cli_support.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <fmt/format.h>

#include <map>
#include <tuple>

namespace threefold::cli {

CreatedFiles::~CreatedFiles() {
  for (const auto& path : paths_) {
    std::error_code ignored;  // best effort: the command's own error is what gets reported
    std::filesystem::remove(path, ignored);
  }
}

void write_json_file(const std::filesystem::path& path, const nlohmann::json& json) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path.string()));
  out << json.dump(2) << "\n";
}

std::filesystem::path gtkw_path(const std::filesystem::path& waves) {
  auto path = waves;
  return path.replace_extension(".gtkw");
}

void add_read_options(CLI::App& command, ReadOptions& options) {
  command.add_flag("--skip-bad", options.skip_bad,
                   "Skip bad records (truncated, outside the sensor, time going backwards, ...), "
                   "count them and report them, instead of stopping at the first");
  command
      .add_option_function<std::string>(
          "--sensor",
          [&options](const std::string& size) {
            std::tie(options.width, options.height) = parse_sensor_size(size);
          },
          "Sensor size WIDTHxHEIGHT; events outside it are bad records (default: from the file's "
          "header, else unchecked)")
      ->type_name("WxH");
  command
      .add_option_function<std::string>(
          "--format",
          [&options](const std::string& name) {
            options.format = parse_stream_format(name);
            if (!options.format)
              throw CLI::ValidationError("--format",
                                         "expected dat, dat-legacy, evt2, evt3, text or csv");
          },
          "Read the input as this format instead of sniffing its content: dat, dat-legacy, evt2, "
          "evt3, text, csv")
      ->type_name("FORMAT");
  const std::map<std::string, DatLayoutChoice> layouts{{"auto", DatLayoutChoice::automatic},
                                                       {"cd", DatLayoutChoice::cd},
                                                       {"legacy", DatLayoutChoice::legacy}};
  command
      .add_option("--dat-layout", options.dat_layout,
                  "DAT record layout: cd (x:14 y:14 p:4), legacy (x:9 y:8 p:1, the seed's "
                  "simulator) or auto (from the header and the records)")
      ->transform(CLI::CheckedTransformer(layouts, CLI::ignore_case))
      ->default_str("auto");
  const std::map<std::string, TimeUnit> units{{"s", TimeUnit::seconds},
                                              {"ms", TimeUnit::milliseconds},
                                              {"us", TimeUnit::microseconds},
                                              {"ns", TimeUnit::nanoseconds}};
  command.add_option("--time-unit", options.time_unit, "Unit of the time column of text and CSV")
      ->transform(CLI::CheckedTransformer(units, CLI::ignore_case))
      ->default_str("us");
  command.add_flag("--one-based", options.one_based,
                   "Text and CSV coordinates start at 1 (e.g. moving_persons.stereo.txt)");
  const std::map<std::string, PolarityEncoding> polarities{{"auto", PolarityEncoding::automatic},
                                                           {"01", PolarityEncoding::zero_one},
                                                           {"pm1", PolarityEncoding::minus_plus}};
  command
      .add_option("--polarity", options.polarity,
                  "Text polarity encoding: 01 (0 = OFF), pm1 (-1/+1) or auto")
      ->transform(CLI::CheckedTransformer(polarities, CLI::ignore_case))
      ->default_str("auto");
  command
      .add_option("--left-camera", options.left_camera_id,
                  "Camera id of the left camera in a text file's camera column")
      ->default_val(0);
}

std::string with_commas(uint64_t value) {
  const std::string digits = std::to_string(value);
  std::string out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

std::string format_rate(double events_per_s) {
  if (events_per_s >= 1e6) return fmt::format("{:.2f} Mev/s", events_per_s / 1e6);
  if (events_per_s >= 1e3) return fmt::format("{:.1f} kev/s", events_per_s / 1e3);
  return fmt::format("{:.0f} ev/s", events_per_s);
}

std::pair<int, int> parse_sensor_size(const std::string& text) {
  int width = 0, height = 0;
  if (std::sscanf(text.c_str(), "%dx%d", &width, &height) != 2 || width <= 0 || height <= 0)
    throw CLI::ValidationError("--sensor", "expected WIDTHxHEIGHT, e.g. 320x240");
  return {width, height};
}

int64_t parse_duration_us(const std::string& text, const char* option) {
  double value = 0;
  char unit[8] = {0};
  if (std::sscanf(text.c_str(), "%lf%7s", &value, unit) < 1 || !(value > 0))
    throw CLI::ValidationError(option, "expected a duration such as 1ms, 500us, 0.01s");
  const std::string u = unit;
  const double scale = u == "s" ? 1e6 : u == "ms" ? 1e3 : (u == "us" || u.empty()) ? 1.0 : -1;
  if (scale < 0) throw CLI::ValidationError(option, "unit must be s, ms or us");
  return std::max<int64_t>(1, static_cast<int64_t>(value * scale));
}

void report_reading(const ReadSummary& read) {
  if (read.rounded_time_events)
    fmt::print(stderr,
               "{}: warning: {} timestamps had fractions of a microsecond and were rounded (the "
               "first on {}): if the file's times are in seconds or milliseconds, give "
               "--time-unit s or ms\n",
               read.path.string(), with_commas(read.rounded_time_events), read.first_rounded_time);
  if (read.bad_records.total() == 0) return;
  fmt::print(stderr, "{}: skipped {} bad records:\n{}", read.path.string(),
             with_commas(read.bad_records.total()), read.bad_records.summary());
}

void report_reading(const std::vector<ReadSummary>& reads) {
  for (const ReadSummary& read : reads) report_reading(read);
}

}  // namespace threefold::cli
