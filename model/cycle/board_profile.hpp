#pragma once
// The board and host the cycle model's host side runs on (DESIGN 4.2): PCIe transfers, kernel
// launches, global-memory bandwidth, the host's own work per event. A JSON file whose every
// figure names its source or says it is an assumption; any figure can be overridden.
#include <filesystem>
#include <map>
#include <string>

namespace threefold::model {

struct BoardFigure {
  double value = 0;
  std::string source;
};

struct BoardProfile {
  std::string name, description;
  std::map<std::string, BoardFigure> figures;

  double operator[](const std::string& figure) const;
  // NAME=VALUE; throws std::invalid_argument for unknown names and bad values.
  void override_with(const std::string& assignment);

  // "de5net" (model/data/board_de5net.json) or a path.
  static BoardProfile load(const std::string& name_or_path);
};

}  // namespace threefold::model
