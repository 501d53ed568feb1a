#pragma once
// The options of commands that take a user's kernel file as aoc does: the file, -D NAME[=VALUE]
// and -I DIR, each one value per occurrence, before or after the file.
#include <CLI/CLI.hpp>

#include <vector>

#include "estimator/channel_graph.hpp"
#include "frontend/sdk_frontend.hpp"

namespace threefold::cli {

void add_kernel_file_options(CLI::App& command, model::SdkSource& source);

// Compiles the file and readies it for the estimator (model::prepare_for_hls), printing clang's
// warnings to stderr; a FrontendError is printed as the compiler-style text and ends the command
// with status 1.
model::SdkModule compile_kernel_file(const model::SdkSource& source);

// What threefold check finds in a compiled kernel file beyond clang's diagnostics: the channel
// rules (the graph's findings) and HDL functions without a C model. `graph` is filled for the
// caller that lists the channel operations.
std::vector<model::CheckFinding> kernel_file_findings(const model::SdkModule& module,
                                                      model::ChannelGraph* graph = nullptr);

// Prints each finding to stderr as "error: ..." or "warning: ..."; returns how many of each.
struct FindingCounts {
  size_t errors = 0, warnings = 0;
};
FindingCounts print_findings(const std::vector<model::CheckFinding>& findings);

}  // namespace threefold::cli
