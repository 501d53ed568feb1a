#pragma once
// The co-simulation's verdict (DESIGN 8): are the RTL's level events the golden build's, and are
// the RTL's cycles within the tolerance of the cycle model's prediction? The tool prints it and
// exits with its status; tests assert the status.
#include <cmath>
#include <optional>

namespace threefold::cosim {

enum class CosimStatus : int { ok = 0, error = 1, events_differ = 3, cycles_differ = 4 };

struct CosimVerdict {
  bool events_identical = false;
  std::optional<double> rtl_over_model_cycles;  // nullopt: the model was not run
  double tolerance = 0.10;
  bool cycles_within_tolerance() const {
    return !rtl_over_model_cycles || std::abs(*rtl_over_model_cycles - 1) <= tolerance;
  }
  CosimStatus status() const {
    if (!events_identical) return CosimStatus::events_differ;
    return cycles_within_tolerance() ? CosimStatus::ok : CosimStatus::cycles_differ;
  }
};

}  // namespace threefold::cosim
