#pragma once
// The channel graph of a report: kernels as nodes, channels as edges (labelled with depth and,
// after a model run, maximum fill and stall cycles), a deadlock's wait-for cycle in red; laid
// out and drawn as SVG by Graphviz's library (libgvc, "dot" layout).
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace threefold::report {

struct GraphNode {
  std::string name;
  bool host = false;     // the host's end of host pipes and of a blocked wait
  bool blocked = false;  // blocked when a deadlock was found
};

struct GraphEdge {
  std::string from, to;
  std::string label;
  bool wait_for = false;  // a blocked call of the deadlock's wait-for cycle
  bool blocked = false;   // a blocked call outside that cycle
};

struct ChannelGraphPicture {
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  GraphNode& node(const std::string& name);
};

// From an estimate's JSON (report/estimate_json.hpp); `timing` (a timing report's JSON, or null)
// adds fills and stalls; `deadlock` ({"blocked": [...], "cycle": [...]}, or null) the wait-for
// edges.
ChannelGraphPicture channel_graph_picture(const nlohmann::json& estimate,
                                          const nlohmann::json& timing,
                                          const nlohmann::json& deadlock);

std::string graph_dot(const ChannelGraphPicture& graph);
// The SVG element Graphviz draws for a DOT graph (no XML prolog); throws on a layout error.
std::string render_svg(const std::string& dot);

}  // namespace threefold::report
