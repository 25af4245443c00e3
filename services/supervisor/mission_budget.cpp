#include "supervisor/mission_budget.hpp"

#include <algorithm>
#include <cmath>

#include "supervisor/text.hpp"

namespace swap::supervisor {
namespace {

bool started(const MissionState& m) { return m.behaviour != Mode::kIdle; }

}  // namespace

double MissionBudget::missionTimeLeft(const MissionState& m, double now_s) const {
  if (!started(m)) return params_.mission_time_budget_s;
  return params_.mission_time_budget_s - (now_s - m.start_time_s);
}

double MissionBudget::timeToHome(const MissionState& m, double now_s) const {
  if (!started(m)) return 0.0;
  // The straight line is a lower bound of any path home; a fresh planner estimate refines it.
  double estimate = distance(where(m.home), m.home) / params_.homing_speed_mps;
  if (planner_time_to_home_ && now_s - planner_time_to_home_->second <= params_.time_to_home_max_age_s)
    estimate = std::max(estimate, planner_time_to_home_->first);
  return estimate;
}

double MissionBudget::spare(const MissionState& m, double now_s) const {
  return missionTimeLeft(m, now_s) - timeToHome(m, now_s) - params_.return_home_reserve_s;
}

double MissionBudget::behaviourTimeLeft(const MissionState& m, double now_s) const {
  switch (m.behaviour) {
    case Mode::kExploration:
      return std::max(0.0, params_.exploration_time_s - m.exploration_elapsed_s);
    case Mode::kHoleCoverage: {
      const auto it = m.semantics.find(m.active_semantic);
      const double used = it == m.semantics.end() ? 0.0 : it->second.hole_time_this_round_s;
      return std::max(0.0, params_.hole_coverage_time_s - used);
    }
    case Mode::kInspection:
      return std::max(0.0, spare(m, now_s));
    case Mode::kReturnHome:
      return std::max(0.0, missionTimeLeft(m, now_s));
    default:
      return 0.0;
  }
}

std::optional<std::string> MissionBudget::returnHomeDue(const MissionState& m, double now_s) const {
  const double left = missionTimeLeft(m, now_s);
  const double to_home = timeToHome(m, now_s);
  if (left > to_home + params_.return_home_reserve_s) return std::nullopt;
  return "time budget: " + seconds(left) + " left <= " + seconds(to_home) + " to home + " +
         seconds(params_.return_home_reserve_s) + " reserve";
}

void MissionBudget::charge(MissionState& m, Mode mode, double dt_s) {
  switch (mode) {
    case Mode::kExploration:
      m.exploration_elapsed_s += dt_s;
      break;
    case Mode::kHoleCoverage: {
      auto& record = m.semantics.at(m.active_semantic);
      record.status.hole_coverage_time_s += dt_s;
      record.hole_time_this_round_s += dt_s;
      break;
    }
    case Mode::kInspection:
      m.semantics.at(m.active_semantic).status.inspection_time_s += dt_s;
      break;
    default:
      break;
  }
}

void HomeEstimate::planned(double now_s, double time_to_home_s, double path_cost_s) {
  if (!std::isfinite(time_to_home_s) || time_to_home_s < 0) return;
  const double along_path = std::isfinite(path_cost_s) && path_cost_s > 0 ? kPathValidityFactor * path_cost_s : 0.0;
  planner_ = {now_s + std::max(kMinValidityS, along_path), time_to_home_s};
}

double HomeEstimate::estimate(double now_s, double retrace_length_m, double homing_speed_mps) const {
  // The planner's graph usually knows a much shorter way home than the flown trajectory.
  double estimate = retrace_length_m / homing_speed_mps;
  if (planner_ && now_s < planner_->first) estimate = std::min(estimate, planner_->second);
  return estimate;
}

}  // namespace swap::supervisor
