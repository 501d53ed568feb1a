#pragma once
// One entry point for every design on every build: what `threefold run` and `verify` call.
#include <optional>
#include <string>

#include "designs/seed_designs.hpp"
#include "pocl/pocl_kernels.hpp"

namespace threefold {

// ir: the model build's IR compiled natively, untimed (the cycle model's first step).
enum class Target { golden, pocl, ir };
std::string_view target_name(Target target);
std::optional<Target> parse_target(std::string_view name);

struct RunSpec {
  std::string design;  // "software" or a seed design
  Target target = Target::golden;
  KernelConfig config;
  PoclMode pocl_mode = PoclMode::automatic;
};

struct RunOutcome {
  DesignRun run;
  std::string execution_mode;
  std::map<std::string, int> channel_max_fill;
};

// The software reference ignores the target. Throws std::invalid_argument for unknown designs.
RunOutcome run_design(const RunSpec& spec, std::span<const Event> events);

}  // namespace threefold
