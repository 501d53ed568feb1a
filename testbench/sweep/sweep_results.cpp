#include "sweep/sweep_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <stdexcept>
#include <system_error>

#include "sweep/sweep_point.hpp"

namespace threefold::sweep {
namespace {

double number_at(const nlohmann::json& j, const char* key, double fallback = 0) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : fallback;
}

bool usable(const nlohmann::json& r) {
  return !r.contains("error") && r.value("identical_to_reference", false) && r.value("fits", false);
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string cell(const nlohmann::json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return csv_field(value.get<std::string>());
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_float()) return fmt::format("{:.6g}", value.get<double>());
  return csv_field(value.dump());
}

nlohmann::json at_path(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* node = &j;
  for (const char* key : path) {
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &node->at(key);
  }
  return *node;
}

}  // namespace

std::filesystem::path point_file(const std::filesystem::path& out_dir, const std::string& key) {
  return out_dir / "points" / (key + ".json");
}

std::optional<nlohmann::json> stored_result(const std::filesystem::path& out_dir,
                                            const SweepSpec& spec, const SweepPoint& point) {
  const std::string key = point_key(spec, point);
  std::ifstream in(point_file(out_dir, key));
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("key", "") != key) return std::nullopt;
  return j;
}

void store_result(const std::filesystem::path& out_dir, const nlohmann::json& result) {
  const std::filesystem::path path = point_file(out_dir, result.at("key").get<std::string>());
  std::filesystem::create_directories(path.parent_path());
  auto temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary);
    out << result.dump(2) << "\n";
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", temporary.string()));
  }
  std::filesystem::rename(temporary, path);
}

double resource_share(const nlohmann::json& r) {
  const nlohmann::json& res = r.at("resources");
  return std::max(number_at(res, "alm_share"), number_at(res, "m20k_share"));
}

std::vector<size_t> pareto_front(const std::vector<nlohmann::json>& results) {
  std::vector<size_t> front;
  for (size_t i = 0; i < results.size(); ++i) {
    if (!usable(results[i])) continue;
    const double share = resource_share(results[i]);
    const double rate = number_at(results[i], "input_rate_mev_per_s");
    bool dominated = false;
    for (size_t j = 0; j < results.size() && !dominated; ++j) {
      if (j == i || !usable(results[j])) continue;
      const double s = resource_share(results[j]),
                   r = number_at(results[j], "input_rate_mev_per_s");
      dominated = s <= share && r >= rate && (s < share || r > rate);
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](size_t a, size_t b) {
    return resource_share(results[a]) < resource_share(results[b]);
  });
  return front;
}

void write_results(const std::filesystem::path& out_dir, const SweepSpec& spec,
                   const std::vector<nlohmann::json>& results, const std::vector<size_t>& front) {
  std::filesystem::create_directories(out_dir);
  {
    nlohmann::json j = {{"sweep_file", spec.file.string()},
                        {"design", spec.design},
                        {"points", results},
                        {"pareto", front}};
    std::ofstream(out_dir / "results.json") << j.dump(2) << "\n";
  }
  std::set<std::string> parameters;
  for (const SweepPoint& p : spec.points)
    for (const auto& [name, value] : p) parameters.insert(name);
  std::ofstream csv(out_dir / "results.csv");
  csv << "point";
  for (const std::string& p : parameters) csv << "," << csv_field(p);
  csv << ",alms,registers,m20k_blocks,memory_bits,dsp_blocks,alm_share,m20k_share,fits,fmax_mhz,"
         "input_rate_mev_per_s,display_rate_kev_per_s,latency_p50_us,latency_p99_us,"
         "latency_max_us,bottleneck_kernel,bottleneck_loop,identical_to_reference,pareto,error\n";
  const std::set<size_t> on_front(front.begin(), front.end());
  for (size_t i = 0; i < results.size(); ++i) {
    const nlohmann::json& r = results[i];
    csv << i;
    for (const std::string& p : parameters)
      csv << "," << cell(at_path(r, {"parameters", p.c_str()}));
    for (const char* key : {"alms", "registers", "m20k_blocks", "memory_bits", "dsp_blocks",
                            "alm_share", "m20k_share"})
      csv << "," << cell(at_path(r, {"resources", key}));
    csv << "," << cell(at_path(r, {"fits"})) << "," << cell(at_path(r, {"fmax_mhz"})) << ","
        << cell(at_path(r, {"input_rate_mev_per_s"})) << ","
        << cell(at_path(r, {"display_rate_kev_per_s"}));
    for (const char* q : {"p50", "p99", "max"}) csv << "," << cell(at_path(r, {"latency_us", q}));
    csv << "," << cell(at_path(r, {"bottleneck", "kernel"})) << ","
        << cell(at_path(r, {"bottleneck", "loop"})) << ","
        << cell(at_path(r, {"identical_to_reference"})) << ","
        << (on_front.count(i) ? "true" : "false") << "," << cell(at_path(r, {"error"})) << "\n";
  }
  if (!csv)
    throw std::runtime_error(fmt::format("{}: cannot write", (out_dir / "results.csv").string()));
}

}  // namespace threefold::sweep
