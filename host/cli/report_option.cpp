#include "cli/report_option.hpp"

#include <fmt/format.h>

#include <fstream>

#include "designs/streaming_design.hpp"
#include "estimator/cost_model.hpp"
#include "estimator/design_estimate.hpp"
#include "report/estimate_json.hpp"
#include "report/html_report.hpp"
#include "support/source_paths.hpp"

namespace threefold::cli {

void add_report_option(CLI::App& command, ReportOptions& options) {
  CLI::Option* report =
      command
          .add_option_function<std::string>(
              "--report",
              [&options](const std::string& path) {
                try {
                  report::check_report_can_be_written(path);
                } catch (const std::runtime_error& e) {
                  throw CLI::ValidationError("--report", e.what());
                }
                options.path = path;
              },
              "Also write one self-contained HTML report (opens offline) to FILE.html")
          ->type_name("FILE.html");
  command
      .add_option_function<std::vector<std::string>>(
          "--report-image",
          [&options](const std::vector<std::string>& files) {
            for (const std::string& f : files) options.images.emplace_back(f);
          },
          "A PNG to show in the report, e.g. a frame of threefold render (repeatable)")
      ->check(CLI::ExistingFile)
      ->needs(report)
      ->allow_extra_args(false)
      ->type_name("PNG");
}

nlohmann::json paper_table1_json() {
  std::ifstream in(model::model_data_dir() / "paper_table1.json");
  return nlohmann::json::parse(in);
}

std::vector<std::filesystem::path> seed_kernel_files(const std::vector<std::string>& designs) {
  std::vector<std::filesystem::path> files;
  for (const std::string& design : designs)
    files.push_back(threefold_source_dir() / "kernels" / "stereo" / (design + ".cl"));
  return files;
}

nlohmann::json seed_design_report(const std::string& kind, const std::string& title,
                                  const std::vector<std::string>& designs,
                                  const std::map<std::string, std::string>& defines) {
  nlohmann::json estimates = nlohmann::json::array();
  for (const std::string& design : designs)
    if (design == streaming_design_name)
      estimates.push_back(report::estimate_json(estimate_streaming_design(defines)));
    else if (design != "software")
      estimates.push_back(report::estimate_json(model::estimate_design(design, defines)));
  nlohmann::json document = {{"kind", kind},
                             {"title", title},
                             {"summary", nlohmann::json::array()},
                             {"estimates", estimates},
                             {"paper_table1", paper_table1_json()}};
  document["sources"] = report::kernel_sources(estimates, seed_kernel_files(designs));
  return document;
}

std::string joined_paths(const std::vector<std::filesystem::path>& paths) {
  std::string joined;
  for (const auto& path : paths) joined += (joined.empty() ? "" : " ") + path.string();
  return joined;
}

void add_summary(nlohmann::json& document, const std::string& label, const std::string& value) {
  document["summary"].push_back(nlohmann::json::array({label, value}));
}

void write_report(const ReportOptions& options, nlohmann::json document) {
  const std::filesystem::path& path = options.path;
  report::add_channel_graphs(document);
  for (const std::filesystem::path& image : options.images)
    document["images"].push_back(
        {{"caption", image.filename().string()}, {"png_base64", report::base64_of_file(image)}});
  report::write_html_report(path, document);
  fmt::print("wrote {} ({:.0f} KiB)\n", path.string(),
             double(std::filesystem::file_size(path)) / 1024);
}

}  // namespace threefold::cli
