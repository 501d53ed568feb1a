#pragma once
// One self-contained HTML report (DESIGN: reports): the report's data as JSON inside the page,
// drawn by our own script with Chart.js inlined (vendored from npm by scripts/setup-deps.sh) and
// the channel graph as inline SVG, so the file opens offline.
//
// The data document: {"kind": "estimate" | "run" | "verify" | "depths" | "testbench",
// "title", "summary": [[label, value], ...], "verdict": {"text", "ok"}, and any of
// "estimates" (estimate JSONs), "paper_table1", "sources" ({file: text}), "graphs",
// "timings" ([{"label", "timing"}]), "verify" (verify rows), "depths" ({"channels": [...],
// "trials": [...]}), "deadlock" ({"text", "blocked", "cycle"}), "images" ([{"caption",
// "png_base64"}])}.
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace threefold::report {

// Fails (std::runtime_error naming the path and why) when a report cannot be written there, or
// when the reports' scripts are not installed: before a run, not after it. Leaves no file.
void check_report_can_be_written(const std::filesystem::path& path);

void write_html_report(const std::filesystem::path& path, const nlohmann::json& document);

// Every "file:line" location in an estimate JSON, resolved to the text of its file among
// `files` and the files of their folders: the "sources" of a report.
nlohmann::json kernel_sources(const nlohmann::json& estimates,
                              const std::vector<std::filesystem::path>& files);

// "graphs": per estimate of the document, its channel graph as inline SVG ("svg"; "error" when
// Graphviz cannot draw it), with the fills and stalls of the timing of the same design (its
// "design" names the estimate's) and, when there is one estimate, the document's deadlock.
void add_channel_graphs(nlohmann::json& document);

// A PNG as base64 for "images".
std::string base64_of_file(const std::filesystem::path& path);

}  // namespace threefold::report
