#include "supervisor/mission_types.hpp"

#include "core/params.hpp"
#include "swap_msgs/enum_names.hpp"

namespace swap::supervisor {
namespace {

// The supervisor's enums are the IDL's, value for value: the node casts between them.
namespace m = msgs::mission;
namespace p = msgs::planner;
static_assert(int(Mode::kIdle) == m::MODE_IDLE && int(Mode::kExploration) == m::MODE_EXPLORATION &&
              int(Mode::kHoleCoverage) == m::MODE_HOLE_COVERAGE && int(Mode::kInspection) == m::MODE_INSPECTION &&
              int(Mode::kPaused) == m::MODE_PAUSED && int(Mode::kHold) == m::MODE_HOLD &&
              int(Mode::kReturnHome) == m::MODE_RETURN_HOME && int(Mode::kDone) == m::MODE_DONE &&
              int(Mode::kAborted) == m::MODE_ABORTED && msgs::kCountMissionMode == 9);
static_assert(int(SemanticPhase::kDetected) == m::SEMANTIC_DETECTED &&
              int(SemanticPhase::kHoleCoverage) == m::SEMANTIC_HOLE_COVERAGE &&
              int(SemanticPhase::kHolesDone) == m::SEMANTIC_HOLES_DONE &&
              int(SemanticPhase::kInspection) == m::SEMANTIC_INSPECTION &&
              int(SemanticPhase::kInspected) == m::SEMANTIC_INSPECTED && msgs::kCountSemanticPhase == 5);
static_assert(int(Command::kStart) == m::COMMAND_START && int(Command::kPause) == m::COMMAND_PAUSE &&
              int(Command::kResume) == m::COMMAND_RESUME && int(Command::kAbort) == m::COMMAND_ABORT &&
              int(Command::kReturnHome) == m::COMMAND_RETURN_HOME && msgs::kCountCommandKind == 5);
static_assert(int(Behaviour::kExploration) == p::BEHAVIOUR_EXPLORATION &&
              int(Behaviour::kHoleCoverage) == p::BEHAVIOUR_HOLE_COVERAGE &&
              int(Behaviour::kInspection) == p::BEHAVIOUR_INSPECTION &&
              int(Behaviour::kReturnHome) == p::BEHAVIOUR_RETURN_HOME && msgs::kCountBehaviour == 4);
static_assert(int(PlanStatus::kFound) == p::PLAN_FOUND && int(PlanStatus::kNoGain) == p::PLAN_NO_GAIN &&
              int(PlanStatus::kNoPath) == p::PLAN_NO_PATH && int(PlanStatus::kTimedOut) == p::PLAN_TIMED_OUT &&
              int(PlanStatus::kMapNotReady) == p::PLAN_MAP_NOT_READY &&
              int(PlanStatus::kInvalid) == p::PLAN_INVALID_REQUEST && msgs::kCountPlanStatus == 6);

}  // namespace

std::string_view toString(Mode mode) { return msgs::name(static_cast<m::MissionMode>(mode)); }
std::string_view toString(Behaviour behaviour) { return msgs::name(static_cast<p::Behaviour>(behaviour)); }
std::string_view toString(SemanticPhase phase) { return msgs::name(static_cast<m::SemanticPhase>(phase)); }
std::string_view toString(Command command) { return msgs::name(static_cast<m::CommandKind>(command)); }
std::string_view toString(PlanStatus status) { return msgs::name(static_cast<p::PlanStatus>(status)); }

std::string_view toString(Service service) {
  switch (service) {
    case Service::kPlanner:
      return "planner";
    case Service::kMapping:
      return "mapping";
    case Service::kVehicle:
      return "vehicle";
  }
  return "unknown";
}

std::string_view toString(Action::Kind kind) {
  switch (kind) {
    case Action::Kind::kRequestPlan:
      return "request_plan";
    case Action::Kind::kSendPath:
      return "send_path";
    case Action::Kind::kHold:
      return "hold";
    case Action::Kind::kRetraceHome:
      return "retrace_home";
    case Action::Kind::kMissionDone:
      return "mission_done";
    case Action::Kind::kMissionAborted:
      return "mission_aborted";
  }
  return "unknown";
}

void Params::validate() const {
  constexpr double kMaxCount = 4294967295.0;
  core::ParamCheck()
      .range("exploration_time_s", exploration_time_s, {0, 1e7})
      .above("hole_coverage_time_s", hole_coverage_time_s, 0, 1e6)
      .range("mission_time_budget_s", mission_time_budget_s, {1, 1e7})
      .range("return_home_reserve_s", return_home_reserve_s, {0, 1e5})
      .range("homing_speed_mps", homing_speed_mps, {0.01, 50})
      .range("home_radius_m", home_radius_m, {0, 100})
      .range("time_to_home_max_age_s", time_to_home_max_age_s, {0, 1e6})
      .range("hold_timeout_s", hold_timeout_s, {0.1, 3600})
      .range("planner_timeout_s", planner_timeout_s, {0.1, 3600})
      .range("planning_time_budget_s", planning_time_budget_s, {0.01, 3600})
      .rule("planning_time_budget_s", planning_time_budget_s < planner_timeout_s,
            "must be < planner_timeout_s (the planner needs time to answer)")
      .range("plan_retry_delay_s", plan_retry_delay_s, {0, 3600})
      .range("map_not_ready_timeout_s", map_not_ready_timeout_s, {0, 1e6})
      .range("max_consecutive_failures", max_consecutive_failures, {1, 1000})
      .range("path_timeout_factor", path_timeout_factor, {1, 1000})
      .range("path_timeout_margin_s", path_timeout_margin_s, {0, 1e6})
      .range("min_semantic_faces", min_semantic_faces, {1, kMaxCount})
      .range("min_holes_for_coverage", min_holes_for_coverage, {0, kMaxCount})
      .range("inspected_share_complete", inspected_share_complete, {0.01, 1})
      .range("max_inspection_passes", max_inspection_passes, {1, 100})
      .range("min_inspection_pass_gain", min_inspection_pass_gain, {0, 1})
      .range("reopen_face_growth", reopen_face_growth, {0, 1e3})
      .range("max_residual_sweeps", max_residual_sweeps, {0, 100})
      .range("sweep_on_while_budget_left", sweep_on_while_budget_left, {0, 1})
      .range("max_residual_hole_passes", max_residual_hole_passes, {0, 100})
      .range("min_sweep_time_s", min_sweep_time_s, {0, 1e6})
      .range("mesh_wait_s", mesh_wait_s, {0, 3600})
      .range("min_sighted_points", min_sighted_points, {1, kMaxCount})
      .range("max_timeline_entries", static_cast<double>(max_timeline_entries), {1, 1e7})
      .done();
}

}  // namespace swap::supervisor
