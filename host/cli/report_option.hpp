#pragma once
// --report FILE.html on the commands that write an HTML report (report/html_report.hpp): the
// path is checked when the command line is parsed, before any run, and the document's common
// parts (the paper's Table 1, seed kernels' sources) come from here.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace threefold::cli {

struct ReportOptions {
  std::filesystem::path path;                 // --report; empty: no report
  std::vector<std::filesystem::path> images;  // --report-image: PNGs to show in it
};

// --report FILE.html and --report-image PNG (repeatable).
void add_report_option(CLI::App& command, ReportOptions& options);

// The paper's Table 1 (model/data/paper_table1.json).
nlohmann::json paper_table1_json();

// The kernel files of seed designs (kernels/stereo/DESIGN.cl), for "sources".
std::vector<std::filesystem::path> seed_kernel_files(const std::vector<std::string>& designs);

// A report document for seed designs: kind, title, their estimates with these defines (the
// Stratix V cost model), the paper's Table 1 and the kernels' sources; the caller adds the
// summary, timings, verdict.
nlohmann::json seed_design_report(const std::string& kind, const std::string& title,
                                  const std::vector<std::string>& designs,
                                  const std::map<std::string, std::string>& defines);

// The paths, space-separated (a summary's "recording").
std::string joined_paths(const std::vector<std::filesystem::path>& paths);

// One [label, value] row of the document's "summary".
void add_summary(nlohmann::json& document, const std::string& label, const std::string& value);

// Adds the channel graphs and the images, writes the report and says so.
void write_report(const ReportOptions& options, nlohmann::json document);

}  // namespace threefold::cli
