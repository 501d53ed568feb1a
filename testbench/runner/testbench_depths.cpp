#include "runner/testbench_depths.hpp"

#include <memory>

#include "cycle/cycle_sim.hpp"
#include "frontend/sdk_program.hpp"
#include "model_cycle/sdk_model_backend.hpp"
#include "native/sdk_native_build.hpp"
#include "runner/testbench_run.hpp"

namespace threefold::testbench {

TestbenchDepths search_testbench_depths(
    Testbench& testbench, const model::SdkProgram& program, int max_depth, double fraction,
    const std::function<void(const std::map<std::string, int>&)>& on_trial) {
  const auto native = std::make_shared<model::SdkNative>(
      model::build_sdk_native(testbench.source(), model::SdkBuild::timed));
  TestbenchDepths result;
  for (const model::ChannelInfo& c : program.channels)
    for (uint64_t i = 0; i < c.elements(); ++i)
      result.declared[c.element_name(i)] = c.depth > 0 ? c.depth : 1;
  for (const auto& [name, depth] : testbench.depths) result.declared[name] = depth;

  const model::DepthTrial trial =
      [&](const std::map<std::string, int>& depths) -> std::optional<uint64_t> {
    if (on_trial) on_trial(depths);
    std::map<std::string, int> all = result.declared;
    for (const auto& [name, depth] : depths) all[name] = depth;
    native->reset_kernel_memories();  // every trial is the program's first run
    auto backend = make_sdk_model_backend(native, {0, all});
    try {
      return run_testbench(testbench, program, *backend, "model").result.cycles;
    } catch (const model::DeadlockError&) {
      return std::nullopt;
    }
  };
  result.declared_cycles = trial(result.declared);
  result.channels = model::search_depths(trial, result.declared, max_depth, fraction);
  return result;
}

}  // namespace threefold::testbench
