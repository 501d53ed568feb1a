#include "report/channel_graph_svg.hpp"

#include <fmt/format.h>
#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <algorithm>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace threefold::report {

GraphNode& ChannelGraphPicture::node(const std::string& name) {
  for (GraphNode& n : nodes)
    if (n.name == name) return n;
  nodes.push_back({name, name == "host", false});
  return nodes.back();
}

namespace {

// Stall cycles per channel, summed over the kernels that stalled on it (either end).
std::map<std::string, uint64_t> stalls_by_channel(const nlohmann::json& timing) {
  std::map<std::string, uint64_t> stalls;
  if (timing.is_null()) return stalls;
  const nlohmann::json kernels = timing.value("kernels", nlohmann::json::array());
  for (const auto& k : kernels) {
    const nlohmann::json by_channel =
        k.value("stalled_cycles_by_channel", nlohmann::json::object());
    for (const auto& [key, cycles] : by_channel.items())
      stalls[key.substr(0, key.rfind(" ("))] += cycles.get<uint64_t>();
  }
  return stalls;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

ChannelGraphPicture channel_graph_picture(const nlohmann::json& estimate,
                                          const nlohmann::json& timing,
                                          const nlohmann::json& deadlock) {
  ChannelGraphPicture g;
  for (const auto& k : estimate.at("kernels")) g.node(k.at("name").get<std::string>());
  std::map<std::string, int> max_fill;
  if (!timing.is_null())
    for (const auto& c : timing.value("channels", nlohmann::json::array()))
      max_fill[c.at("name").get<std::string>()] = c.at("max_fill").get<int>();
  const auto stalls = stalls_by_channel(timing);
  for (const auto& c : estimate.at("channels")) {
    const std::string name = c.at("name").get<std::string>();
    auto writers = c.at("writers").get<std::vector<std::string>>();
    auto readers = c.at("readers").get<std::vector<std::string>>();
    if (writers.empty()) writers.push_back("host");
    if (readers.empty()) readers.push_back("host");
    std::string label = c.value("host_pipe", false)
                            ? fmt::format("{}\nhost pipe", name)
                            : fmt::format("{}\ndepth {}", name, c.at("depth").get<int>());
    if (const auto fill = max_fill.find(name); fill != max_fill.end())
      label += fmt::format("\nmax fill {}", fill->second);
    if (const auto stall = stalls.find(name); stall != stalls.end() && stall->second > 0)
      label += fmt::format("\nstalled {} cycles", stall->second);
    for (const std::string& w : writers)
      for (const std::string& r : readers) {
        g.node(w);
        g.node(r);
        g.edges.push_back({w, r, label, false, false});
      }
  }
  if (deadlock.is_null()) return g;
  const auto cycle = deadlock.value("cycle", std::vector<std::string>{});
  const auto in_cycle = [&](const std::string& from, const std::string& to) {
    for (size_t i = 0; i + 1 < cycle.size(); ++i)
      if (cycle[i] == from && cycle[i + 1] == to) return true;
    return false;
  };
  for (const auto& b : deadlock.value("blocked", nlohmann::json::array())) {
    const std::string waiter = b.at("waiter").get<std::string>();
    std::string waits_for = b.value("waits_for", "");
    g.node(waiter).blocked = true;
    if (waits_for.empty()) continue;
    g.node(waits_for);
    const bool looped = in_cycle(waiter, waits_for);
    std::string label =
        b.value("channel", "").empty()
            ? fmt::format("waits for\n{}", b.at("operation").get<std::string>())
            : fmt::format("blocked {} of {} ({}/{})\nat {}", b.at("operation").get<std::string>(),
                          b.at("channel").get<std::string>(), b.value("fill", 0),
                          b.value("depth", 0), b.value("location", "?"));
    g.edges.push_back({waiter, waits_for, label, looped, !looped});
  }
  return g;
}

std::string graph_dot(const ChannelGraphPicture& graph) {
  std::string dot =
      "digraph channels {\n  rankdir=LR;\n  bgcolor=\"transparent\";\n"
      "  node [shape=box, style=\"rounded,filled\", fillcolor=\"#eef3fb\", color=\"#3b5b92\", "
      "fontname=\"Helvetica\", fontsize=11];\n"
      "  edge [color=\"#3b5b92\", fontname=\"Helvetica\", fontsize=9];\n";
  for (const GraphNode& n : graph.nodes) {
    std::string attributes =
        fmt::format("label={}, id={}", quoted(n.name), quoted("node-" + n.name));
    if (n.host) attributes += ", shape=ellipse, fillcolor=\"#f4f4f4\"";
    if (n.blocked) attributes += ", color=\"#c62828\", penwidth=2";
    dot += fmt::format("  {} [{}];\n", quoted(n.name), attributes);
  }
  for (const GraphEdge& e : graph.edges) {
    std::string attributes = fmt::format("label={}", quoted(e.label));
    if (e.wait_for)
      attributes +=
          ", color=\"#c62828\", fontcolor=\"#c62828\", penwidth=2.5, style=dashed, "
          "class=\"wait-for\"";
    else if (e.blocked)
      attributes += ", color=\"#e57373\", fontcolor=\"#c62828\", style=dashed, class=\"blocked\"";
    else
      attributes += ", class=\"channel\"";
    dot += fmt::format("  {} -> {} [{}];\n", quoted(e.from), quoted(e.to), attributes);
  }
  return dot + "}\n";
}

// One Graphviz context for the process, never freed: Graphviz 2.42's text layout (its pango
// plugin) caches the last font it measured, and a second context then reads the first one's
// freed font name (a heap-use-after-free under AddressSanitizer, with two graphs in one report).
GVC_t* graphviz_context() {
  static GVC_t* const context = gvContext();
  if (!context) throw std::runtime_error("Graphviz: no context");
  return context;
}

std::string render_svg(const std::string& dot) {
  GVC_t* const context = graphviz_context();
  const std::unique_ptr<Agraph_t, int (*)(Agraph_t*)> graph(agmemread(dot.c_str()), agclose);
  if (!graph) throw std::runtime_error("Graphviz could not read the channel graph");
  if (gvLayout(context, graph.get(), "dot") != 0)
    throw std::runtime_error("Graphviz could not lay out the channel graph");
  char* data = nullptr;
  unsigned int length = 0;
  const int rendered = gvRenderData(context, graph.get(), "svg", &data, &length);
  std::string svg = rendered == 0 && data ? std::string(data, length) : std::string();
  if (data) gvFreeRenderData(data);
  gvFreeLayout(context, graph.get());
  if (svg.empty()) throw std::runtime_error("Graphviz could not draw the channel graph as SVG");
  return svg.substr(std::min(svg.find("<svg"), svg.size()));
}

}  // namespace threefold::report
