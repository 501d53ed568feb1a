#include "designs/design_runner.hpp"

#include <chrono>
#include <stdexcept>

#include "golden/golden_kernels.hpp"
#include "model_ir/ir_kernels.hpp"

namespace threefold {

std::string_view target_name(Target target) {
  switch (target) {
    case Target::golden:
      return "golden";
    case Target::pocl:
      return "pocl";
    case Target::model:
      return "model";
    case Target::ir:
      return "ir";
  }
  return "?";
}

std::optional<Target> parse_target(std::string_view name) {
  if (name == "golden") return Target::golden;
  if (name == "pocl") return Target::pocl;
  if (name == "model") return Target::model;
  if (name == "ir") return Target::ir;
  return std::nullopt;
}

RunOutcome run_design(const RunSpec& spec, std::span<const Event> events) {
  RunOutcome outcome;
  const StereoParams& params = spec.config.params;
  if (spec.design == "software") {
    const auto start = std::chrono::steady_clock::now();
    SoftwarePipeline pipeline(params);
    pipeline.record_aggregated(&outcome.run.device_events);
    pipeline.push(events, outcome.run.disparities);
    pipeline.finish(outcome.run.disparities);
    outcome.run.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    outcome.run.counts = pipeline.counts();
    outcome.run.device_stage = "aggregated";
    outcome.run.canonical_order = true;
    outcome.execution_mode = "software reference on the CPU";
    return outcome;
  }
  const auto design = parse_design(spec.design);
  if (!design) throw std::invalid_argument("unknown design '" + spec.design + "'");
  std::unique_ptr<DesignKernels> kernels;
  switch (spec.target) {
    case Target::golden:
      kernels = make_golden_kernels(*design, spec.config);
      break;
    case Target::pocl:
      kernels = make_pocl_kernels(*design, spec.config, spec.pocl_mode);
      break;
    case Target::model:
      kernels = model::make_model_kernels(*design, spec.config, spec.model);
      break;
    case Target::ir:
      kernels = model::make_ir_kernels(*design, spec.config);
      break;
  }
  outcome.run = run_seed_design(*design, *kernels, events, params, spec.config.packet_events);
  outcome.execution_mode = kernels->execution_mode();
  outcome.channel_max_fill = kernels->channel_max_fill();
  if (auto* timed = dynamic_cast<model::ModelKernels*>(kernels.get())) {
    outcome.timing = timed->report(events.size());
    if (!spec.model.waves.empty()) timed->write_waves(spec.model.waves);
  }
  return outcome;
}

}  // namespace threefold
