#pragma once
// A sweep file (YAML, read like a testbench file): one design, the streams it runs on, and the
// parameter points, as a grid (every combination) and/or a list. A parameter is a kernel define
// (NAME), a channel depth of the cycle model (depth.CHANNEL), a board-profile figure
// (board.FIGURE) or the stream (stream). Errors read FILE:LINE: KEY: what is wrong.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/read_options.hpp"

namespace threefold::sweep {

// One stereo recording: LEFT RIGHT, or one file with a camera column, and how to read it.
struct SweepStream {
  std::string name;
  std::vector<std::filesystem::path> files;
  ReadOptions read;
};

// A point: every parameter's value, as written (kernel defines, depths, board figures, stream).
using SweepPoint = std::map<std::string, std::string>;

struct SweepSpec {
  std::filesystem::path file;
  std::string design;                                // "streaming" or a seed design
  std::vector<SweepStream> streams;                  // in the file's order
  std::map<std::string, std::string> board_figures;  // board: FIGURE: VALUE, as board.FIGURE
  std::vector<SweepPoint> points;  // the grid's combinations, then the listed points
};

// Throws testbench::TestbenchError.
SweepSpec read_sweep_file(const std::filesystem::path& path);

// The stream a point runs on.
const SweepStream& point_stream(const SweepSpec& spec, const SweepPoint& point);

// "SAD_PARALLEL=16 depth.expired=4 stream=scene", for progress lines and tables.
std::string point_text(const SweepPoint& point);

}  // namespace threefold::sweep
