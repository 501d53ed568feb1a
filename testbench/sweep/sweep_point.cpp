#include "sweep/sweep_point.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>

#include "cycle/cycle_sim.hpp"
#include "designs/design_runner.hpp"
#include "designs/streaming_design.hpp"
#include "estimator/cost_model.hpp"
#include "estimator/design_estimate.hpp"
#include "stereo/software_pipeline.hpp"
#include "stereo/stereo_recording.hpp"
#include "support/content_hash.hpp"

namespace threefold::sweep {
namespace {

bool starts_with(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }

RunSpec run_spec(const SweepSpec& spec, const SweepPoint& point, const StereoRecording& rec) {
  RunSpec run;
  run.design = spec.design;
  run.target = Target::model;
  run.config.params.width = rec.width;
  run.config.params.height = rec.height;
  for (const auto& [name, value] : point) {
    if (name == "stream") continue;
    if (starts_with(name, "depth."))
      run.model.depths[name.substr(6)] = std::stoi(value);
    else if (starts_with(name, "board."))
      run.model.board_overrides.push_back(name.substr(6) + "=" + value);
    else
      run.config.extra_defines[name] = value;
  }
  return run;
}

model::DesignEstimate estimate(const SweepSpec& spec, const KernelConfig& config) {
  if (spec.design == streaming_design_name) return estimate_streaming_design(config.defines());
  return model::estimate_design(spec.design, config.defines());
}

nlohmann::json resources_json(const model::DesignEstimate& e) {
  const model::Device& d = e.device;
  return {{"alms", e.total.alms},
          {"registers", e.total.registers},
          {"m20k_blocks", e.total.m20k_blocks},
          {"memory_bits", e.total.m20k_bits},
          {"dsp_blocks", e.total.dsp_blocks},
          {"alm_share", e.total.alms / d.alms},
          {"m20k_share", e.total.m20k_blocks / d.m20k_blocks}};
}

// The kernel busiest on the model, with the loop the estimator says limits it.
nlohmann::json bottleneck_json(const model::TimingReport& timing,
                               const model::DesignEstimate& estimate) {
  const Bottleneck b = find_bottleneck(timing, estimate);
  if (!b.kernel) return nullptr;
  nlohmann::json j = {
      {"kernel", b.kernel->name},
      {"busy_share",
       timing.total_cycles ? double(b.kernel->busy_cycles) / double(timing.total_cycles) : 0.0}};
  if (b.loop) {
    j["loop"] = b.loop->location;
    j["ii"] = b.loop->ii;
    j["ii_reason"] = b.loop->ii_reason;
  }
  return j;
}

// A stream file's contents, hashed once per process (a sweep asks for every point's key).
uint64_t stream_hash(const std::filesystem::path& file, uint64_t seed) {
  static std::mutex mutex;
  static std::map<std::filesystem::path, uint64_t> hashes;
  const std::lock_guard lock(mutex);
  auto [it, added] = hashes.try_emplace(file, 0);
  if (added) {
    std::ifstream in(file, std::ios::binary);
    std::string block(1 << 16, '\0');
    uint64_t hash = content_hash(file.string());
    while (in.read(block.data(), std::streamsize(block.size())) || in.gcount() > 0)
      hash = content_hash(std::string_view(block.data(), size_t(in.gcount())), hash);
    it->second = hash;
  }
  return content_hash(std::to_string(it->second), seed);
}

}  // namespace

std::string point_key(const SweepSpec& spec, const SweepPoint& point) {
  uint64_t hash = content_hash(spec.design);
  for (const auto& [name, value] : point) hash = content_hash(name + "=" + value + ";", hash);
  for (const auto& file : point_stream(spec, point).files) hash = stream_hash(file, hash);
  // The kernels, and the estimator's and the board's figures, make the result too.
  hash = folder_contents_hash(model::model_data_dir(), hash);
  return fmt::format("{:016x}", kernel_sources_hash(hash));
}

nlohmann::json run_sweep_point(const SweepSpec& spec, const SweepPoint& point) {
  nlohmann::json result = {{"parameters", point}, {"key", point_key(spec, point)}};
  try {
    const SweepStream& stream = point_stream(spec, point);
    const StereoRecording recording = load_stereo_recording(stream.files, stream.read);
    const RunSpec run = run_spec(spec, point, recording);
    const model::DesignEstimate e = estimate(spec, run.config);
    result["resources"] = resources_json(e);
    result["fmax_mhz"] = e.fmax_mhz;
    result["fits"] =
        e.total.alms <= 0.7 * e.device.alms && e.total.m20k_blocks <= 0.7 * e.device.m20k_blocks;

    RunOutcome outcome = run_design(run, recording.events);
    const model::TimingReport& timing = *outcome.timing;
    result["input_events"] = timing.input_events;
    result["disparity_events"] = timing.disparity_events;
    result["modelled_ms"] = timing.modelled_s() * 1e3;
    result["input_rate_mev_per_s"] = double(timing.input_events) / timing.modelled_s() / 1e6;
    result["display_rate_kev_per_s"] = timing.display_rate() / 1e3;
    if (timing.latency_max_cycles)
      result["latency_us"] = {{"p50", timing.seconds(*timing.latency_p50_cycles) * 1e6},
                              {"p99", timing.seconds(*timing.latency_p99_cycles) * 1e6},
                              {"max", timing.seconds(*timing.latency_max_cycles) * 1e6}};
    nlohmann::json kernels = nlohmann::json::array();
    for (const model::KernelStats& k : timing.kernels)
      kernels.push_back({{"name", k.name},
                         {"busy_cycles", k.busy_cycles},
                         {"stalled_cycles", k.stalled_cycles()},
                         {"stalled_by_channel", k.stalled_cycles_by_channel}});
    result["kernels"] = kernels;
    result["bottleneck"] = bottleneck_json(timing, e);

    // The software reference on the same stream: a canonical-order design must equal it.
    std::vector<DisparityEvent> reference;
    SoftwarePipeline pipeline(run.config.params);
    pipeline.push(recording.events, reference);
    pipeline.finish(reference);
    result["identical_to_reference"] = reference == outcome.run.disparities;
  } catch (const model::DeadlockError& e) {
    result["error"] = fmt::format("deadlock: {}", e.what());
  } catch (const std::exception& e) {
    result["error"] = e.what();
  }
  return result;
}

}  // namespace threefold::sweep
