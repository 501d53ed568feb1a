// threefold info: what is in an event file (format, sensor, counts, span, rates, polarity).
#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "io/open_reader.hpp"
#include "io/stereo_source.hpp"
#include "io/stream_stats.hpp"

namespace threefold::cli {
namespace {

struct InfoArgs {
  std::vector<std::filesystem::path> files;
  std::filesystem::path left, right;
  ReadOptions read;
  bool json = false;
  int64_t rate_bin_us = 0;
  std::filesystem::path rate_csv;
};

struct FileReport {
  std::string name;
  StreamHeader header;
  StreamStats stats;
  bool stereo = false;
  uint64_t skipped = 0;
  uint64_t held_time_events = 0;
  uint64_t trigger_words = 0, other_words = 0;
};

std::string sensor_line(const StreamHeader& header, const CameraStats& stats) {
  if (header.width && header.height)
    return fmt::format("{}x{} (from the {})", *header.width, *header.height,
                       header.geometry_source);
  if (stats.events == 0) return "unknown (no header geometry, no events)";
  return fmt::format(
      "{}x{} (from the coordinate range: x {}..{}, y {}..{}; no geometry in the file)",
      stats.max_x + 1, stats.max_y + 1, stats.min_x, stats.max_x, stats.min_y, stats.max_y);
}

void print_camera(const CameraStats& s, const char* indent) {
  fmt::print("{}events       {}\n", indent, with_commas(s.events));
  if (s.events == 0) return;
  fmt::print("{}time span    {} .. {} us ({:.3f} ms)\n", indent, s.first_t_us, s.last_t_us,
             s.span_us() / 1e3);
  // Rates of a stream shorter than the peak's window say nothing (a mean above the peak).
  if (s.span_us() <= 0)
    fmt::print("{}mean rate    n/a (every event at one time)\n", indent);
  else
    fmt::print("{}mean rate    {}\n", indent, format_rate(s.mean_rate_ev_per_s()));
  if (s.span_us() < CameraStats::peak_window_us)
    fmt::print("{}peak rate    n/a (the events span less than the 1 ms window)\n", indent);
  else
    fmt::print("{}peak rate    {} (1 ms window at {} us, {} events)\n", indent,
               format_rate(s.peak_rate_ev_per_s()), s.peak_window_start_us,
               with_commas(s.peak_window_events));
  const double on = 100.0 * static_cast<double>(s.positive) / static_cast<double>(s.events);
  fmt::print("{}polarity     {:.1f}% ON, {:.1f}% OFF\n", indent, on, 100.0 - on);
}

nlohmann::json camera_json(const CameraStats& s) {
  nlohmann::json j{{"events", s.events}};
  if (s.events == 0) return j;
  j["first_t_us"] = s.first_t_us;
  j["last_t_us"] = s.last_t_us;
  j["mean_rate_ev_per_s"] = s.mean_rate_ev_per_s();
  j["peak_rate_ev_per_s"] = s.peak_rate_ev_per_s();
  j["peak_window_start_us"] = s.peak_window_start_us;
  j["positive"] = s.positive;
  j["negative"] = s.events - s.positive;
  j["x_range"] = {s.min_x, s.max_x};
  j["y_range"] = {s.min_y, s.max_y};
  return j;
}

template <typename Source>
void accumulate(Source& source, FileReport& report, std::unique_ptr<RateTimeline>& timeline) {
  EventChunk chunk;
  while (source.read(chunk)) {
    report.stats.add(chunk.events);
    if (timeline) timeline->add(chunk.events);
  }
}

void write_rate_csv(const RateTimeline& timeline, const std::filesystem::path& path, bool stereo) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw std::runtime_error(fmt::format("{}: cannot create", path.string()));
  std::fputs(stereo ? "bin_start_us,left_ev_per_s,right_ev_per_s,total_ev_per_s\n"
                    : "bin_start_us,ev_per_s\n",
             file);
  const double scale = 1e6 / static_cast<double>(timeline.bin_us());
  for (size_t k = 0; k < timeline.counts().size(); ++k) {
    const auto& c = timeline.counts()[k];
    const int64_t start =
        timeline.first_bin_start_us() + static_cast<int64_t>(k) * timeline.bin_us();
    if (stereo) {
      fmt::print(file, "{},{:.0f},{:.0f},{:.0f}\n", start, static_cast<double>(c[0]) * scale,
                 static_cast<double>(c[1]) * scale, static_cast<double>(c[0] + c[1]) * scale);
    } else {
      fmt::print(file, "{},{:.0f}\n", start, static_cast<double>(c[0] + c[1]) * scale);
    }
  }
  std::fclose(file);
}

// A terminal sparkline of the rate, so bursts (the paper's Figure 6) show at a glance.
void print_rate_summary(const RateTimeline& timeline) {
  static const char* bars[] = {" ", "▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};
  const auto& counts = timeline.counts();
  if (counts.empty()) return;
  constexpr size_t columns = 72;
  const size_t per_column = (counts.size() + columns - 1) / columns;
  std::vector<uint64_t> sums;
  for (size_t k = 0; k < counts.size(); k += per_column) {
    uint64_t sum = 0;
    for (size_t j = k; j < std::min(counts.size(), k + per_column); ++j)
      sum += counts[j][0] + counts[j][1];
    sums.push_back(sum);
  }
  const uint64_t peak = *std::max_element(sums.begin(), sums.end());
  std::string line;
  for (uint64_t s : sums) line += bars[peak ? (s * 8 + peak - 1) / peak : 0];
  const double bin_s =
      static_cast<double>(timeline.bin_us() * static_cast<int64_t>(per_column)) / 1e6;
  fmt::print("  rate         |{}|\n", line);
  fmt::print("               one column = {:.3g} s; full height = {}\n", bin_s,
             format_rate(static_cast<double>(peak) / bin_s));
}

void run_info(const InfoArgs& args) {
  std::vector<FileReport> reports;
  std::unique_ptr<RateTimeline> timeline;  // only with --rate
  auto make_timeline = [&] {
    timeline = args.rate_bin_us > 0 ? std::make_unique<RateTimeline>(args.rate_bin_us) : nullptr;
  };
  nlohmann::json json_out = nlohmann::json::array();

  auto finish = [&](FileReport& report, const std::vector<const EventReader*>& readers) {
    for (const EventReader* reader : readers) {
      report_reading(reader->summary());
      report.skipped += reader->bad_records().total();
      report.held_time_events += reader->held_time_events();
      report.trigger_words += reader->trigger_words();
      report.other_words += reader->other_words();
    }
    if (args.json) {
      nlohmann::json j{{"file", report.name},
                       {"format", std::string(stream_format_name(report.header.format))},
                       {"all", camera_json(report.stats.all)},
                       {"skipped_bad_records", report.skipped},
                       {"held_time_events", report.held_time_events},
                       {"trigger_words", report.trigger_words},
                       {"other_words", report.other_words}};
      if (report.header.width) j["sensor"] = {*report.header.width, *report.header.height};
      if (report.stereo) {
        j["left"] = camera_json(report.stats.per_camera[0]);
        j["right"] = camera_json(report.stats.per_camera[1]);
      }
      json_out.push_back(j);
    } else {
      fmt::print("{}\n", report.name);
      fmt::print("  format       {}\n", stream_format_name(report.header.format));
      if (!report.header.detail.empty()) fmt::print("               {}\n", report.header.detail);
      fmt::print("  sensor       {}\n", sensor_line(report.header, report.stats.all));
      print_camera(report.stats.all, "  ");
      if (report.held_time_events)
        fmt::print(
            "  note         {} events' times held at the newest time (EVT 3.0 TIME_LOW "
            "back-steps within {} us)\n",
            with_commas(report.held_time_events), args.read.evt3_backstep_tolerance_us);
      if (report.skipped)
        fmt::print("  skipped      {} bad records\n", with_commas(report.skipped));
      if (report.stereo) {
        for (Camera camera : {Camera::left, Camera::right}) {
          fmt::print("  {} camera\n", camera_name(camera));
          print_camera(report.stats.per_camera[static_cast<size_t>(camera)], "    ");
        }
      }
      if (timeline) print_rate_summary(*timeline);
    }
    if (timeline && !args.rate_csv.empty()) {
      std::filesystem::path csv = args.rate_csv;
      if (args.files.size() > 1)
        csv.replace_filename(csv.stem().string() + "_" + std::to_string(reports.size()) +
                             csv.extension().string());
      write_rate_csv(*timeline, csv, report.stereo);
      if (!args.json) fmt::print("  rate CSV     {}\n", csv.string());
    }
    reports.push_back(std::move(report));
  };

  if (!args.left.empty() || !args.right.empty()) {
    if (args.left.empty() || args.right.empty())
      throw CLI::ValidationError("--left/--right", "give both a left and a right file");
    make_timeline();
    auto source = StereoSource::open_pair(args.left, args.right, args.read);
    FileReport report{fmt::format("{} + {}", args.left.string(), args.right.string()),
                      source.readers()[0]->header(),
                      {},
                      true};
    accumulate(source, report, timeline);
    finish(report, source.readers());
  }
  for (const auto& path : args.files) {
    make_timeline();
    auto reader = open_reader(path, args.read);
    FileReport report{path.string(), reader->header(), {}, reader->header().has_camera_column};
    if (report.stereo) {
      auto source = StereoSource::from_single(std::move(reader));
      accumulate(source, report, timeline);
      finish(report, source.readers());
    } else {
      accumulate(*reader, report, timeline);
      finish(report, {reader.get()});
    }
  }
  if (args.json) fmt::print("{}\n", json_out.dump(2));
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Describe event files: format, sensor size, event count, time span, mean and peak rate,\n"
      "polarity balance; per camera for stereo input (a file with a camera column, or\n"
      "--left/--right). The format is sniffed from the content, never the extension.\n"
      "Examples:\n"
      "  threefold info recording.raw\n"
      "  threefold info --left-camera 1 nstlogo_disp12-8-3.stereo.txt\n"
      "  threefold info --rate 1ms --rate-csv rate.csv --left l.dat --right r.dat");
  cmd->add_option("files", args->files, "Event files (DAT, EVT 2.0/3.0 RAW, text, CSV)")
      ->check(CLI::ExistingPath);
  cmd->add_option("--left", args->left, "Left camera file of a stereo pair")
      ->check(CLI::ExistingFile);
  cmd->add_option("--right", args->right, "Right camera file of a stereo pair")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", args->json, "Print the report as JSON");
  cmd->add_option_function<std::string>(
         "--rate",
         [args](const std::string& text) { args->rate_bin_us = parse_duration_us(text, "--rate"); },
         "Show the event rate over time in bins of this width (e.g. 1ms)")
      ->type_name("WIDTH");
  cmd->add_option("--rate-csv", args->rate_csv,
                  "Write the rate over time as CSV (needs --rate; default bins of 1 ms)");
  add_read_options(*cmd, args->read);
  cmd->callback([args] {
    if (!args->rate_csv.empty() && args->rate_bin_us == 0) args->rate_bin_us = 1000;
    if (args->files.empty() && args->left.empty())
      throw CLI::ValidationError("files", "give at least one event file (or --left and --right)");
    run_info(*args);
  });
}

}  // namespace threefold::cli
