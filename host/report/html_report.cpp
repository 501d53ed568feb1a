#include "report/html_report.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "report/channel_graph_svg.hpp"
#include "support/source_paths.hpp"

namespace threefold::report {
namespace {

std::filesystem::path web_dir() { return threefold_source_dir() / "host" / "report" / "web"; }

std::filesystem::path chart_js_path() {
  return web_dir() / "node_modules" / "chart.js" / "dist" / "chart.umd.min.js";
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(
        fmt::format("{}: cannot read: {}", path.string(), std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Text inlined into a <script> element must not close it.
std::string script_safe(std::string text) {
  for (size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3))
    text.replace(at, 2, "<\\/");
  return text;
}

void replace_once(std::string& text, const std::string& placeholder, const std::string& with) {
  const size_t at = text.find(placeholder);
  if (at == std::string::npos)
    throw std::logic_error(fmt::format("report template: no {}", placeholder));
  text.replace(at, placeholder.size(), with);
}

}  // namespace

void check_report_can_be_written(const std::filesystem::path& path) {
  if (!std::filesystem::exists(chart_js_path()))
    throw std::runtime_error(fmt::format(
        "{}: missing, so no HTML report can be written: run scripts/setup-deps.sh (it installs "
        "the reports' npm packages from host/report/web/package-lock.json)",
        chart_js_path().string()));
  const bool existed = std::filesystem::exists(path);
  if (existed && std::filesystem::is_directory(path))
    throw std::runtime_error(fmt::format("{}: cannot write the report: a folder", path.string()));
  {
    std::ofstream probe(path, std::ios::app);
    if (!probe)
      throw std::runtime_error(
          fmt::format("{}: cannot write the report: {}", path.string(), std::strerror(errno)));
  }
  if (!existed) std::filesystem::remove(path);
}

void write_html_report(const std::filesystem::path& path, const nlohmann::json& document) {
  std::string page = read_text(web_dir() / "report.html");
  replace_once(page, "/*THREEFOLD_CSS*/", read_text(web_dir() / "report.css"));
  replace_once(page, "/*THREEFOLD_CHART_JS*/", script_safe(read_text(chart_js_path())));
  replace_once(page, "/*THREEFOLD_REPORT_JS*/", script_safe(read_text(web_dir() / "report.js")));
  std::string title;
  for (char c : document.value("title", std::string("threefold report")))
    title += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  replace_once(page, "THREEFOLD_TITLE", title);
  replace_once(
      page, "/*THREEFOLD_DATA*/",
      script_safe(document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)));
  std::ofstream out(path, std::ios::binary);
  out << page;
  out.close();
  if (!out)
    throw std::runtime_error(
        fmt::format("{}: cannot write the report: {}", path.string(), std::strerror(errno)));
}

nlohmann::json kernel_sources(const nlohmann::json& estimates,
                              const std::vector<std::filesystem::path>& files) {
  std::set<std::string> wanted;
  const auto want = [&](const std::string& location) {
    const size_t colon = location.rfind(':');
    if (colon != std::string::npos && colon > 0) wanted.insert(location.substr(0, colon));
  };
  for (const auto& estimate : estimates)
    for (const auto& k : estimate.at("kernels")) {
      for (const auto& l : k.at("loops")) want(l.at("location").get<std::string>());
      const nlohmann::json lines = k.value("by_line", nlohmann::json::object());
      for (const auto& [line, r] : lines.items()) want(line);
    }
  std::map<std::string, std::filesystem::path> found;
  for (const std::filesystem::path& file : files) {
    if (wanted.count(file.filename().string())) found.try_emplace(file.filename().string(), file);
    std::error_code error;
    const auto folder =
        file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
    for (const auto& entry : std::filesystem::directory_iterator(folder, error))
      if (entry.is_regular_file() && wanted.count(entry.path().filename().string()))
        found.try_emplace(entry.path().filename().string(), entry.path());
  }
  nlohmann::json sources = nlohmann::json::object();
  for (const auto& [name, file] : found) sources[name] = read_text(file);
  return sources;
}

void add_channel_graphs(nlohmann::json& document) {
  const auto estimates = document.value("estimates", nlohmann::json::array());
  const auto timings = document.value("timings", nlohmann::json::array());
  const nlohmann::json deadlock = document.value("deadlock", nlohmann::json(nullptr));
  nlohmann::json graphs = nlohmann::json::array();
  for (const auto& estimate : estimates) {
    const std::string design = estimate.at("design").get<std::string>();
    nlohmann::json timing = nullptr;
    for (const auto& t : timings)
      if (t.at("timing").value("design", "") == design) {
        timing = t.at("timing");
        break;
      }
    nlohmann::json graph = {{"design", design}};
    try {
      graph["svg"] = render_svg(graph_dot(channel_graph_picture(
          estimate, timing, estimates.size() == 1 ? deadlock : nlohmann::json(nullptr))));
    } catch (const std::exception& e) {
      graph["error"] = e.what();
    }
    graphs.push_back(std::move(graph));
  }
  if (!graphs.empty()) document["graphs"] = std::move(graphs);
}

std::string base64_of_file(const std::filesystem::path& path) {
  static constexpr char digits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::string bytes = read_text(path);
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const auto at = [&](size_t j) { return j < bytes.size() ? uint32_t(uint8_t(bytes[j])) : 0u; };
    const uint32_t word = at(i) << 16 | at(i + 1) << 8 | at(i + 2);
    out += digits[word >> 18 & 63];
    out += digits[word >> 12 & 63];
    out += i + 1 < bytes.size() ? digits[word >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? digits[word & 63] : '=';
  }
  return out;
}

}  // namespace threefold::report
