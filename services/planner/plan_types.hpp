#pragma once
// What every planner returns (exploration, return home, hole coverage, inspection): a path, an
// outcome and its name. Kept apart from any one planner so that each depends only on these.

#include <chrono>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace swap::planner {

struct PlannedPath {
  std::vector<core::Vec3> points;
  std::vector<double> yaws;
  std::vector<double> pitches;  ///< camera elevation per point [rad]; empty = level
  double length() const;
};

enum class PlanOutcome { kFound, kNoGain, kNoPath, kMapNotReady };

/// Ends a plan: `result` gets the outcome, the reason and its compute time since `started`.
template <class Result>
Result finishPlan(Result& result, PlanOutcome outcome, const std::string& reason,
                  std::chrono::steady_clock::time_point started) {
  result.outcome = outcome;
  result.reason = reason;
  result.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

inline const char* outcomeName(PlanOutcome o) {
  switch (o) {
    case PlanOutcome::kFound:
      return "found";
    case PlanOutcome::kNoGain:
      return "no_gain";
    case PlanOutcome::kNoPath:
      return "no_path";
    case PlanOutcome::kMapNotReady:
      return "map_not_ready";
  }
  return "?";
}

}  // namespace swap::planner
