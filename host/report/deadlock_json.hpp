#pragma once
// A cycle-model deadlock as a report's "deadlock": {"text", "cycle_number", "blocked": [...],
// "cycle": [kernels around the wait-for cycle]}.
#include <nlohmann/json_fwd.hpp>

#include "cycle/cycle_sim.hpp"

namespace threefold::report {

nlohmann::json deadlock_json(const model::DeadlockError& deadlock);

}  // namespace threefold::report
