#pragma once
// One entry point for every design on every build: what `threefold run` and `verify` call.
#include <optional>
#include <string>

#include "designs/seed_designs.hpp"
#include "model_cycle/model_backend.hpp"
#include "pocl/pocl_backend.hpp"

namespace threefold {

// model: the cycle model (timed IR in SystemC, host and board modelled); ir: the same IR
// compiled natively and run untimed in dataflow order.
enum class Target { golden, pocl, model, ir };
std::string_view target_name(Target target);
std::optional<Target> parse_target(std::string_view name);

struct RunSpec {
  std::string design;  // "software", a seed design or "streaming"
  Target target = Target::golden;
  KernelConfig config;
  PoclMode pocl_mode = PoclMode::automatic;
  model::ModelOptions model;  // for Target::model
};

struct RunOutcome {
  DesignRun run;
  std::string execution_mode;
  std::map<std::string, int> channel_max_fill;
  std::optional<model::TimingReport> timing;  // Target::model
};

// The kernel file of a seed design as the builds take it.
PortableProgram portable_program(Design design, const KernelConfig& config);

// The software reference ignores the target. With Target::model and spec.model.waves set, the
// waveform is written too. Throws model::DeadlockError when the model deadlocks, and
// std::invalid_argument for unknown designs.
RunOutcome run_design(const RunSpec& spec, std::span<const Event> events);

// A seed design over a stream read as it runs (EventPackets over a StereoSource), its outputs
// where `outputs` sends them: bounded memory for a stream of any length. `window` is a first
// pass's check of the same stream.
RunOutcome run_design_streamed(const RunSpec& spec, EventPackets& packets,
                               const DeviceTimeWindow& window, const DesignOutputs& outputs);

}  // namespace threefold
