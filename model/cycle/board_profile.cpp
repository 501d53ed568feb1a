#include "cycle/board_profile.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "estimator/cost_model.hpp"

namespace threefold::model {

double BoardProfile::operator[](const std::string& figure) const {
  const auto found = figures.find(figure);
  if (found == figures.end())
    throw std::invalid_argument(fmt::format("board profile {}: no figure {}", name, figure));
  return found->second.value;
}

void BoardProfile::override_with(const std::string& assignment) {
  const size_t equals = assignment.find('=');
  const std::string figure = assignment.substr(0, equals);
  if (equals == std::string::npos || !figures.count(figure)) {
    std::string known;
    for (const auto& [n, f] : figures) known += "\n  " + n;
    throw std::invalid_argument(
        fmt::format("--board-set {}: expected NAME=VALUE with NAME one of:{}", assignment, known));
  }
  try {
    size_t used = 0;
    const double value = std::stod(assignment.substr(equals + 1), &used);
    if (used != assignment.size() - equals - 1 || value < 0) throw std::invalid_argument("");
    figures[figure] = {value, "given on the command line"};
  } catch (const std::exception&) {
    throw std::invalid_argument(
        fmt::format("--board-set {}: the value must be a non-negative number", assignment));
  }
}

BoardProfile BoardProfile::load(const std::string& name_or_path) {
  const bool path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".json");
  const std::filesystem::path file = path ? std::filesystem::path(name_or_path)
                                          : model_data_dir() / ("board_" + name_or_path + ".json");
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error(fmt::format("{}: cannot read the board profile", file.string()));
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
    BoardProfile profile;
    profile.name = json.at("name");
    profile.description = json.value("description", "");
    for (const auto& [figure, entry] : json.at("figures").items()) {
      if (!entry.contains("source"))
        throw std::runtime_error(fmt::format("figure {} has no source", figure));
      profile.figures[figure] = {entry.at("value").get<double>(), entry.at("source")};
    }
    return profile;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", file.string(), e.what()));
  }
}

}  // namespace threefold::model
