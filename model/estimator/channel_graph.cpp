#include "estimator/channel_graph.hpp"

#include <fmt/format.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/Module.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

#include "frontend/channel_lowering.hpp"
#include "frontend/debug_location.hpp"
#include "frontend/sdk_frontend.hpp"
#include "frontend/sdk_program.hpp"

namespace threefold::model {

bool ChannelGraph::has_errors() const {
  return std::any_of(findings.begin(), findings.end(), [](const CheckFinding& f) {
    return f.severity == CheckFinding::Severity::error;
  });
}

std::string display_kernel_name(const std::string& ir_name) {
  const size_t at = ir_name.rfind(".cu");
  if (at == std::string::npos || at + 3 >= ir_name.size()) return ir_name;
  const std::string digits = ir_name.substr(at + 3);
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(uint8_t(c)); }))
    return ir_name;
  return fmt::format("{}[{}]", ir_name.substr(0, at), digits);
}

ChannelGraph check_channels(const llvm::Module& module, const SdkProgram& program) {
  ChannelGraph graph;
  auto error = [&](std::string text) {
    graph.findings.push_back({CheckFinding::Severity::error, std::move(text)});
  };
  auto warning = [&](std::string text) {
    graph.findings.push_back({CheckFinding::Severity::warning, std::move(text)});
  };
  for (const llvm::Function& f : module) {
    if (f.isDeclaration() || f.getCallingConv() != llvm::CallingConv::SPIR_KERNEL) continue;
    for (const llvm::BasicBlock& block : f)
      for (const llvm::Instruction& inst : block) {
        const auto* call = llvm::dyn_cast<llvm::CallInst>(&inst);
        if (!call) continue;
        const auto op = channel_op_of(*call);
        if (!op) continue;
        const ChannelTarget target = channel_target(*call, program);
        ChannelUse use;
        use.kernel = display_kernel_name(f.getName().str());
        use.operation = channel_op_name(*op);
        use.location = location_of(call->getDebugLoc());
        use.host_pipe = target.argument;
        use.blocking = *op == ChannelOp::read || *op == ChannelOp::write;
        const ChannelInfo* info = program.channel(target.channel);
        if (target.argument || !info) {
          use.channel = target.channel;
        } else if (!target.element) {
          error(
              fmt::format("{}: channel array {} is indexed by a value not known at compile "
                          "time in kernel {} (use a constant, the variable of a fully "
                          "unrolled loop, or get_compute_id())",
                          use.location, info->name, use.kernel));
          use.channel = info->name + "[?]";
        } else if (*target.element >= info->elements()) {
          error(fmt::format("{}: channel array {} has {} elements; kernel {} uses element {}",
                            use.location, info->name, info->elements(), use.kernel,
                            *target.element));
          use.channel = info->element_name(*target.element);
        } else {
          use.channel = info->element_name(*target.element);
        }
        graph.uses.push_back(use);
      }
  }

  // Per channel element: its writers and readers (kernel -> lines).
  struct Ends {
    std::map<std::string, std::vector<std::string>> writers, readers;
  };
  std::map<std::string, Ends> ends;
  std::set<std::string> unresolved;  // arrays with an element not known at compile time
  for (const ChannelUse& u : graph.uses) {
    if (u.channel.ends_with("[?]")) unresolved.insert(u.channel.substr(0, u.channel.size() - 3));
    if (u.host_pipe) continue;
    auto& side = u.reads() ? ends[u.channel].readers : ends[u.channel].writers;
    side[u.kernel].push_back(u.location);
  }
  auto describe = [](const std::map<std::string, std::vector<std::string>>& side) {
    std::vector<std::string> parts;
    for (const auto& [kernel, lines] : side)
      parts.push_back(fmt::format("{} at {}", kernel, fmt::join(lines, ", ")));
    return fmt::format("{}", fmt::join(parts, "; "));
  };
  for (const ChannelInfo& c : program.channels) {
    for (uint64_t e = 0; e < c.elements(); ++e) {
      const std::string name = c.element_name(e);
      const Ends& end = ends[name];
      const std::string where = c.location.str();
      if (end.writers.size() > 1)
        error(
            fmt::format("channel {} (declared at {}) is written by {} kernels: {}; a channel "
                        "needs exactly one writer kernel",
                        name, where, end.writers.size(), describe(end.writers)));
      if (end.readers.size() > 1)
        error(
            fmt::format("channel {} (declared at {}) is read by {} kernels: {}; a channel "
                        "needs exactly one reader kernel",
                        name, where, end.readers.size(), describe(end.readers)));
      // An io channel's other end is outside the device; an array with an unresolved index
      // cannot be checked element by element.
      if (c.io || unresolved.count(c.name)) continue;
      if (end.writers.empty() && end.readers.empty())
        warning(fmt::format("channel {} (declared at {}) is never used", name, where));
      else if (end.readers.empty())
        error(fmt::format("channel {} (declared at {}) is written by {} but never read", name,
                          where, describe(end.writers)));
      else if (end.writers.empty())
        error(fmt::format("channel {} (declared at {}) is read by {} but never written", name,
                          where, describe(end.readers)));
    }
  }

  // Cycles in the kernel graph (writer -> reader), each reported once.
  std::map<std::string, std::set<std::string>> next;
  for (const auto& [channel, end] : ends)
    for (const auto& [writer, _] : end.writers)
      for (const auto& [reader, __] : end.readers)
        if (writer != reader) next[writer].insert(reader);
  std::set<std::set<std::string>> seen;
  std::vector<std::string> path;
  std::function<void(const std::string&)> walk = [&](const std::string& k) {
    const auto on_path = std::find(path.begin(), path.end(), k);
    if (on_path != path.end()) {
      std::vector<std::string> loop(on_path, path.end());
      if (seen.insert(std::set<std::string>(loop.begin(), loop.end())).second) {
        loop.push_back(k);
        graph.cycles.push_back(loop);
      }
      return;
    }
    if (path.size() > 64) return;
    path.push_back(k);
    for (const std::string& n : next[k]) walk(n);
    path.pop_back();
  };
  for (const auto& [k, _] : next) walk(k);
  for (const auto& loop : graph.cycles)
    warning(
        fmt::format("the channel graph has a cycle: {} (it deadlocks if every kernel on it "
                    "waits for another)",
                    fmt::join(loop, " -> ")));
  return graph;
}

std::vector<std::string> build_refusals(const llvm::Module& module, const SdkProgram& program) {
  std::vector<std::string> refusals = missing_c_models(program);
  std::set<std::string> seen(refusals.begin(), refusals.end());
  for (const CheckFinding& f : check_channels(module, program).findings)
    if (f.severity == CheckFinding::Severity::error && seen.insert(f.message).second)
      refusals.push_back(f.message);
  return refusals;
}

}  // namespace threefold::model
