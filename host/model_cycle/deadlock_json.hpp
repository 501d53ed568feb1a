#pragma once
// A cycle-model deadlock as JSON (a report's "deadlock"): {"text", "at_cycle", "blocked": [...],
// "cycle": [kernels around the wait-for cycle]}.
#include <nlohmann/json_fwd.hpp>

#include "cycle/cycle_sim.hpp"

namespace threefold::model {

nlohmann::json deadlock_json(const DeadlockError& deadlock);

}  // namespace threefold::model
