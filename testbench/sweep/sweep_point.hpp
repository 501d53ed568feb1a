#pragma once
// One point of a sweep: the design's Stratix V estimate with the point's defines, a run on the
// cycle model of the point's stream (its depths, its board figures), and the software
// reference's output on the same stream to compare with. The result is one JSON object with
// every parameter, resources, fmax, modelled rates, latency percentiles, per-kernel stalls and
// the bottleneck; a point whose run fails (a deadlock, an overflow) records the error instead.
// Nothing in it depends on the machine or the run (no wall times): a point's result is the same
// wherever it ran, locally or on a cluster.
#include <nlohmann/json.hpp>

#include "sweep/sweep_file.hpp"

namespace threefold::sweep {

// The key a point's result is stored under: its parameters and the kernel file's contents, so
// a changed kernel runs again and an unchanged point is not run twice (a resumed sweep).
std::string point_key(const SweepSpec& spec, const SweepPoint& point);

nlohmann::json run_sweep_point(const SweepSpec& spec, const SweepPoint& point);

}  // namespace threefold::sweep
