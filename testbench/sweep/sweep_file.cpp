#include "sweep/sweep_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>

#include "designs/design_config.hpp"
#include "file/section_reader.hpp"
#include "file/testbench_detail.hpp"

namespace threefold::sweep {
namespace {

using testbench::detail::Entry;
using testbench::detail::Reader;

const std::vector<std::string> sections{"design", "board", "streams", "grid", "points"};

// A stream: {left: L, right: R} or {file: F}, with how to read it.
SweepStream read_stream(const Reader& r, const Entry& e) {
  SweepStream stream;
  stream.name = e.name;
  if (!testbench::detail::is_identifier(e.name))
    r.error(e, "a stream's name is a name (letters, digits, _)");
  const std::vector<Entry> fields =
      r.fields(e.value, e.key, {"left", "right", "file", "sensor", "one_based", "left_camera"},
               "a map {left: FILE, right: FILE} or {file: FILE}");
  const Entry* left = testbench::detail::find(fields, "left");
  const Entry* right = testbench::detail::find(fields, "right");
  const Entry* file = testbench::detail::find(fields, "file");
  if (file && (left || right))
    r.error(e, "give either file: (one file with a camera column) or left: and right:");
  if (file) {
    stream.files = {r.resolve(r.text(*file, "a file"))};
  } else if (left && right) {
    stream.files = {r.resolve(r.text(*left, "a file")), r.resolve(r.text(*right, "a file"))};
  } else {
    r.error(e, "needs left: and right:, or file:");
  }
  if (const Entry* sensor = testbench::detail::find(fields, "sensor")) {
    const std::string text = r.text(*sensor, "a size WxH");
    int w = 0, h = 0;
    const size_t x = text.find('x');
    const auto parse = [](std::string_view s, int& v) {
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      return ec == std::errc() && end == s.data() + s.size() && v > 0;
    };
    if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), w) ||
        !parse(std::string_view(text).substr(x + 1), h))
      r.error(*sensor, fmt::format("'{}' is not a size WxH (e.g. 320x240)", text));
    stream.read.width = w;
    stream.read.height = h;
  }
  if (const Entry* one_based = testbench::detail::find(fields, "one_based"))
    stream.read.one_based = r.boolean(*one_based);
  if (const Entry* left_camera = testbench::detail::find(fields, "left_camera"))
    stream.read.left_camera_id = r.small_whole(*left_camera, 0);
  return stream;
}

// A parameter's name: NAME (a define), depth.CHANNEL, board.FIGURE or stream.
void check_parameter(const Reader& r, const Entry& e) {
  const std::string& name = e.name;
  if (name == "stream") return;
  for (const char* prefix : {"depth.", "board."})
    if (name.rfind(prefix, 0) == 0) {
      if (name.size() == std::string_view(prefix).size())
        r.error(e, fmt::format("{} needs a name after the dot", prefix));
      return;
    }
  if (!testbench::detail::is_identifier(name))
    r.error(e, "a parameter is a kernel define (NAME), depth.CHANNEL, board.FIGURE or stream");
}

std::string read_value(const Reader& r, const Entry& parameter, const YAML::Node& value,
                       const std::string& key, const SweepSpec& spec) {
  const std::string text = r.text(value, key, "a value (a number or a name)");
  if (parameter.name == "stream") {
    for (const SweepStream& s : spec.streams)
      if (s.name == text) return text;
    std::vector<std::string> names;
    for (const SweepStream& s : spec.streams) names.push_back(s.name);
    r.error(value, key,
            fmt::format("no stream '{}' (streams: {})", text, testbench::detail::join(names)));
  }
  if (parameter.name.rfind("depth.", 0) == 0) r.whole(value, r.place(value, key), 1);
  return text;
}

// Every combination of the grid's values, the first parameter varying slowest.
std::vector<SweepPoint> read_grid(const Reader& r, const Entry& section, const SweepSpec& spec) {
  std::vector<SweepPoint> points{SweepPoint{}};
  for (const Entry& parameter : r.entries(section.value, "grid", "a map PARAMETER: [VALUES]")) {
    check_parameter(r, parameter);
    std::vector<std::string> values;
    if (parameter.value.IsSequence()) {
      for (size_t i = 0; i < parameter.value.size(); ++i)
        values.push_back(read_value(r, parameter, parameter.value[i],
                                    fmt::format("{}[{}]", parameter.key, i), spec));
    } else {
      values.push_back(read_value(r, parameter, parameter.value, parameter.key, spec));
    }
    if (values.empty()) r.error(parameter, "an empty list: give at least one value");
    std::vector<SweepPoint> grown;
    for (const SweepPoint& point : points)
      for (const std::string& value : values) {
        SweepPoint p = point;
        p[parameter.name] = value;
        grown.push_back(std::move(p));
      }
    points = std::move(grown);
  }
  return points;
}

std::vector<SweepPoint> read_points(const Reader& r, const Entry& section, const SweepSpec& spec) {
  if (!section.value.IsSequence())
    r.error(section, fmt::format("expected a list of points ({{NAME: VALUE, ...}}), got {}",
                                 testbench::detail::describe(section.value)));
  std::vector<SweepPoint> points;
  for (size_t i = 0; i < section.value.size(); ++i) {
    const std::string key = fmt::format("points[{}]", i);
    SweepPoint point;
    for (const Entry& parameter : r.entries(section.value[i], key, "a map NAME: VALUE")) {
      check_parameter(r, parameter);
      point[parameter.name] = read_value(r, parameter, parameter.value, parameter.key, spec);
    }
    points.push_back(std::move(point));
  }
  return points;
}

}  // namespace

SweepSpec read_sweep_file(const std::filesystem::path& path) {
  const YAML::Node root = testbench::detail::load_single_document(
      path, "a sweep names at least its design and streams", "a sweep");
  const Reader r(path);
  SweepSpec spec;
  spec.file = path;
  if (!root.IsMap())
    r.error(root, "",
            fmt::format("expected a map of sections ({}), got {}",
                        testbench::detail::join(sections), testbench::detail::describe(root)));
  const std::vector<Entry> top = r.fields(root, "", sections, "a map of sections");
  const Entry* design = testbench::detail::find(top, "design");
  if (!design) r.error(root, "design", "missing: the design to sweep (design: streaming)");
  spec.design = r.text(*design, "a design");
  const std::vector<std::string> designs = all_design_names();
  if (std::find(designs.begin(), designs.end(), spec.design) == designs.end())
    r.error(*design, fmt::format("no design '{}' (designs: {})", spec.design,
                                 testbench::detail::join(designs)));
  const Entry* streams = testbench::detail::find(top, "streams");
  if (!streams) r.error(root, "streams", "missing: the recordings to run on");
  for (const Entry& e : r.entries(streams->value, "streams", "a map NAME: {left, right}"))
    spec.streams.push_back(read_stream(r, e));
  if (spec.streams.empty()) r.error(*streams, "no streams: give at least one");
  if (const Entry* board = testbench::detail::find(top, "board"))
    for (const Entry& figure : r.entries(board->value, "board", "a map FIGURE: VALUE"))
      spec.board_figures["board." + figure.name] = std::to_string(r.number(figure));

  std::vector<SweepPoint> points;
  if (const Entry* grid = testbench::detail::find(top, "grid")) points = read_grid(r, *grid, spec);
  if (const Entry* listed = testbench::detail::find(top, "points")) {
    std::vector<SweepPoint> more = read_points(r, *listed, spec);
    points.insert(points.end(), more.begin(), more.end());
  }
  if (points.empty()) points.push_back({});
  // A point that names no stream runs on each of them; the file's board figures are defaults.
  for (SweepPoint& point : points) {
    for (const auto& [name, value] : spec.board_figures) point.try_emplace(name, value);
    if (point.count("stream")) {
      spec.points.push_back(point);
      continue;
    }
    for (const SweepStream& stream : spec.streams) {
      SweepPoint p = point;
      p["stream"] = stream.name;
      spec.points.push_back(std::move(p));
    }
  }
  return spec;
}

const SweepStream& point_stream(const SweepSpec& spec, const SweepPoint& point) {
  const std::string& name = point.at("stream");
  for (const SweepStream& s : spec.streams)
    if (s.name == name) return s;
  throw std::logic_error("a point names an unknown stream");
}

std::string point_text(const SweepPoint& point) {
  std::vector<std::string> parts;
  for (const auto& [name, value] : point) parts.push_back(name + "=" + value);
  return testbench::detail::join(parts, " ");
}

}  // namespace threefold::sweep
