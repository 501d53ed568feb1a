#include "designs/design_runner.hpp"

#include <chrono>
#include <stdexcept>

#include "designs/streaming_design.hpp"
#include "golden/golden_backend.hpp"
#include "model_ir/ir_backend.hpp"
#include "stereo/stereo_config.h"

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

PortableProgram portable_program(Design design, const KernelConfig& config) {
  const SeedDesign& definition = seed_design(design);
  PortableProgram program;
  program.file = definition.kernel_file;
  program.defines = config.defines();
  program.kernels = definition.kernels;
  program.concurrent_kernels = definition.concurrent_kernels;
  program.largest_channel_depth = uint64_t(config.ca2p_depth);
  // One invocation writes at most one value per event it reads, every pixel, and the end.
  program.values_per_invocation =
      config.packet_events + size_t(NUM_SCR) * config.params.width * config.params.height + 2;
  return program;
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
  EventPackets packets(events, spec.config.packet_events);
  DeviceTimeWindow window(spec.config.params.deadline_us);
  for (const Event& e : events) window.check(e);
  return run_design_streamed(spec, packets, window, {});
}

RunOutcome run_design_streamed(const RunSpec& spec, EventPackets& packets,
                               const DeviceTimeWindow& window, const DesignOutputs& outputs) {
  if (spec.design == streaming_design_name)
    return run_streaming_design(spec, packets, window, outputs);
  const auto design = parse_design(spec.design);
  if (!design) throw std::invalid_argument("unknown design '" + spec.design + "'");
  const PortableProgram program = portable_program(*design, spec.config);
  std::unique_ptr<KernelBackend> backend;
  model::ModelBackend* timed = nullptr;
  switch (spec.target) {
    case Target::golden:
      backend = make_golden_backend(program);
      break;
    case Target::pocl:
      backend = make_pocl_backend(program, spec.pocl_mode);
      break;
    case Target::model: {
      auto model = model::make_model_backend(program, spec.model);
      timed = model.get();
      backend = std::move(model);
      break;
    }
    case Target::ir:
      backend = model::make_ir_backend(program);
      break;
  }
  RunOutcome outcome;
  outcome.run = run_seed_design(*design, *backend, packets, window, spec.config.params, outputs);
  outcome.execution_mode = backend->execution_mode();
  outcome.channel_max_fill = outcome.run.backend.channel_max_fill;
  if (timed) {
    outcome.timing = timed->report(packets.input_events());
    if (!spec.model.waves.empty()) timed->write_waves(spec.model.waves);
  }
  return outcome;
}

}  // namespace threefold
