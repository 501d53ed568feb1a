// threefold check: a user's kernel file through the SDK front end and the static channel checks.
#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/kernel_file_options.hpp"
#include "estimator/channel_graph.hpp"

namespace threefold::cli {
namespace {

struct CheckOptions {
  model::SdkSource source;
  std::string json_path;
};

std::string kernel_kind(const model::KernelInfo& k) {
  std::vector<std::string> parts;
  if (k.autorun) parts.push_back("autorun");
  const bool declared = k.task || k.autorun || k.max_global_work_dim == 0;
  parts.push_back(!k.single_work_item() ? "NDRange"
                  : declared            ? "single work-item"
                                        : "single work-item: calls no work-item function");
  if (k.total_compute_units() > 1)
    parts.push_back(fmt::format("{} compute units", k.total_compute_units()));
  if (k.simd_work_items > 1) parts.push_back(fmt::format("SIMD {}", k.simd_work_items));
  if (k.reqd_work_group_size)
    parts.push_back(fmt::format("work-group {}", fmt::join(*k.reqd_work_group_size, "x")));
  return fmt::format("{}", fmt::join(parts, ", "));
}

void run_check(const CheckOptions& options) {
  model::SdkModule module = compile_kernel_file(options.source);
  model::ChannelGraph graph;
  const std::vector<model::CheckFinding> findings = kernel_file_findings(module, &graph);
  const model::SdkProgram& program = module.program;

  fmt::print("{}: {} kernel{}, {} channel declaration{}\n", options.source.file.string(),
             program.kernels.size(), program.kernels.size() == 1 ? "" : "s",
             program.channels.size(), program.channels.size() == 1 ? "" : "s");
  for (const model::KernelInfo& k : program.kernels)
    fmt::print("  kernel  {:<24} {} ({})\n", k.name, k.location.str(), kernel_kind(k));
  for (const model::ExternalFunction& f : program.modelled_functions)
    fmt::print("  C model {:<24} {} (an HDL library function)\n", f.name, f.location.str());
  for (const model::ChannelInfo& c : program.channels) {
    std::string shape = c.name;
    for (uint64_t e : c.extents) shape += fmt::format("[{}]", e);
    fmt::print("  channel {:<24} {} ({}, {} bytes, depth {}{})\n", shape, c.location.str(),
               c.payload_type, c.payload_bytes, c.depth,
               c.io ? fmt::format(", io(\"{}\")", *c.io) : "");
  }
  fmt::print("channel operations:\n");
  for (const model::ChannelUse& u : graph.uses)
    fmt::print("  {:<24} {:<20} {:<16} {}{}\n", u.kernel, u.operation, u.channel, u.location,
               u.host_pipe ? " (host pipe)" : "");
  // clang's own warnings (printed as a compiler prints them, before this) count too.
  const FindingCounts counts = print_findings(findings);
  const size_t errors = counts.errors;
  size_t warnings = counts.warnings;
  for (size_t at = module.warnings.find(": warning: "); at != std::string::npos;
       at = module.warnings.find(": warning: ", at + 1))
    ++warnings;
  fmt::print("check: {} error{}, {} warning{}\n", errors, errors == 1 ? "" : "s", warnings,
             warnings == 1 ? "" : "s");

  if (!options.json_path.empty()) {
    nlohmann::json j;
    j["file"] = options.source.file.string();
    for (const model::KernelInfo& k : program.kernels)
      j["kernels"].push_back({{"name", k.name},
                              {"location", k.location.str()},
                              {"autorun", k.autorun},
                              {"single_work_item", k.single_work_item()},
                              {"compute_units", k.total_compute_units()},
                              {"simd_work_items", k.simd_work_items}});
    for (const model::ChannelInfo& c : program.channels)
      j["channels"].push_back({{"name", c.name},
                               {"extents", c.extents},
                               {"payload_type", c.payload_type},
                               {"payload_bytes", c.payload_bytes},
                               {"depth", c.depth},
                               {"location", c.location.str()}});
    for (const model::ChannelUse& u : graph.uses)
      j["operations"].push_back({{"kernel", u.kernel},
                                 {"operation", u.operation},
                                 {"channel", u.channel},
                                 {"location", u.location},
                                 {"blocking", u.blocking},
                                 {"host_pipe", u.host_pipe}});
    for (const model::CheckFinding& f : findings)
      j["findings"].push_back(
          {{"severity", f.severity == model::CheckFinding::Severity::error ? "error" : "warning"},
           {"message", f.message}});
    j["errors"] = errors;
    j["warnings"] = warnings;
    std::ofstream(options.json_path) << j.dump(2) << "\n";
  }
  if (errors > 0) throw ExitStatus{1};
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* command = app.add_subcommand(
      "check",
      "Parse a kernel file in the Intel FPGA SDK's syntax and check its channels statically.\n"
      "Each channel element needs exactly one writer kernel and one reader kernel (after\n"
      "unrolling and compute-unit replication, as aoc builds them); channels never written or\n"
      "never read are errors, a cycle in the channel graph a warning. Lists every channel\n"
      "operation, blocking or not, with its line. Syntax and type errors are printed as a\n"
      "compiler prints them. Exit status: 0 clean (warnings allowed), 1 on any error.\n"
      "Example: threefold check my_kernels.cl -D N=64 -I include/");
  add_kernel_file_options(*command, options->source);
  command->add_option("--json", options->json_path, "Also write the findings as JSON to FILE");
  command->callback([options] { run_check(*options); });
}

}  // namespace threefold::cli
