#pragma once
// A design's estimate as JSON (threefold estimate --json, and the reports' resource sections).
#include <nlohmann/json_fwd.hpp>

#include "estimator/design_estimate.hpp"

namespace threefold::report {

nlohmann::json resources_json(const model::Resources& r);
nlohmann::json estimate_json(const model::DesignEstimate& d);

}  // namespace threefold::report
