#include "supervisor/mission_state_machine.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <functional>
#include <map>
#include <limits>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

namespace sv = swap::supervisor;
using Kind = sv::Action::Kind;
using sv::Behaviour;
using sv::Command;
using sv::Liveness;
using sv::Mode;
using sv::PathProgress;
using sv::PlanStatus;
using sv::SemanticPhase;
using sv::Service;

namespace {

// Small, round numbers so that every row's timing can be checked by hand.
sv::Params testParams() {
  sv::Params p;
  p.exploration_time_s = 20.0;
  p.hole_coverage_time_s = 30.0;
  p.mission_time_budget_s = 1000.0;
  p.return_home_reserve_s = 30.0;
  p.homing_speed_mps = 1.0;
  p.home_radius_m = 0.5;
  p.time_to_home_max_age_s = 30.0;
  p.hold_timeout_s = 10.0;
  p.planner_timeout_s = 5.0;
  p.planning_time_budget_s = 3.0;
  p.plan_retry_delay_s = 1.0;
  p.map_not_ready_timeout_s = 10.0;
  p.max_consecutive_failures = 3;
  p.path_timeout_factor = 3.0;
  p.path_timeout_margin_s = 10.0;
  p.min_semantic_faces = 10;
  p.min_holes_for_coverage = 1;
  p.inspected_share_complete = 0.98;
  p.reopen_face_growth = 0.25;
  return p;
}

// One input event. Plan results and path progress refer to the last request / path the machine
// emitted unless `id` is set.
struct Event {
  enum class Type { kCommand, kSemantic, kSighting, kPosition, kPlan, kPath, kHeartbeat, kTimeToHome, kTick };
  Type type = Type::kTick;
  double at = 0.0;
  Command command = Command::kStart;
  sv::SemanticUpdate semantic;
  std::map<sv::SemanticId, std::uint32_t> sighting;
  sv::Vec3 position;
  PlanStatus status = PlanStatus::kFound;
  double cost = 5.0;
  std::optional<std::uint64_t> id;
  PathProgress progress = PathProgress::kArrived;
  Service service = Service::kPlanner;
  Liveness liveness = Liveness::kAlive;
  double value = 0.0;
  std::uint32_t residual_faces = 0;
  std::string reason;
};

Event cmd(double at, Command c) {
  Event e;
  e.type = Event::Type::kCommand;
  e.at = at;
  e.command = c;
  return e;
}
Event plan(double at, PlanStatus s, double cost = 5.0) {
  Event e;
  e.type = Event::Type::kPlan;
  e.at = at;
  e.status = s;
  e.cost = cost;
  return e;
}
Event planResidual(double at, PlanStatus s, std::uint32_t residual_faces, double cost = 5.0) {
  Event e = plan(at, s, cost);
  e.residual_faces = residual_faces;
  return e;
}
Event planFailed(double at, PlanStatus s, std::string reason) {
  Event e = plan(at, s);
  e.reason = std::move(reason);
  return e;
}
Event planId(double at, std::uint64_t id) {
  Event e = plan(at, PlanStatus::kFound);
  e.id = id;
  return e;
}
Event path(double at, PathProgress p = PathProgress::kArrived) {
  Event e;
  e.type = Event::Type::kPath;
  e.at = at;
  e.progress = p;
  return e;
}
Event pathId(double at, std::uint64_t id) {
  Event e = path(at);
  e.id = id;
  return e;
}
Event hb(double at, Service s, Liveness l) {
  Event e;
  e.type = Event::Type::kHeartbeat;
  e.at = at;
  e.service = s;
  e.liveness = l;
  return e;
}
Event tick(double at) {
  Event e;
  e.at = at;
  return e;
}
Event pos(double at, double x, double y = 0.0, double z = 0.0) {
  Event e;
  e.type = Event::Type::kPosition;
  e.at = at;
  e.position = {x, y, z};
  return e;
}
Event sem(double at, sv::SemanticId id, sv::Vec3 c, std::uint32_t holes, double share = 0.1,
          std::uint32_t faces = 100) {
  Event e;
  e.type = Event::Type::kSemantic;
  e.at = at;
  e.semantic = {id, c, holes, share, faces};
  return e;
}
Event seen(double at, std::map<sv::SemanticId, std::uint32_t> points) {
  Event e;
  e.type = Event::Type::kSighting;
  e.at = at;
  e.sighting = std::move(points);
  return e;
}
Event tth(double at, double v) {
  Event e;
  e.type = Event::Type::kTimeToHome;
  e.at = at;
  e.value = v;
  return e;
}

// Drives a machine and remembers the ids it handed out.
struct Harness {
  explicit Harness(const sv::Params& p = testParams()) : m(p) {}

  sv::StepResult apply(const Event& e) {
    switch (e.type) {
      case Event::Type::kCommand: last = m.onCommand(e.at, e.command); break;
      case Event::Type::kSemantic: last = m.onSemanticUpdate(e.at, e.semantic); break;
      case Event::Type::kSighting:
        last = m.onSemanticSighting(e.at, e.sighting);
        break;
      case Event::Type::kPosition: last = m.onRobotPosition(e.at, e.position); break;
      case Event::Type::kPlan: {
        sv::PlanResult r;
        r.request_id = e.id.value_or(last_request);
        r.status = e.status;
        r.path_cost_s = e.cost;
        r.compute_time_s = 0.1;
        r.residual_faces = e.residual_faces;
        r.reason = e.reason;
        last = m.onPlanResult(e.at, r);
        break;
      }
      case Event::Type::kPath: last = m.onPathProgress(e.at, e.id.value_or(last_path), e.progress); break;
      case Event::Type::kHeartbeat: last = m.onHeartbeat(e.at, e.service, e.liveness); break;
      case Event::Type::kTimeToHome: last = m.onTimeToHomeEstimate(e.at, e.value); break;
      case Event::Type::kTick: last = m.tick(e.at); break;
    }
    for (const sv::Action& a : last.actions) {
      if (a.kind == Kind::kRequestPlan) {
        last_request = a.plan.request_id;
        last_plan = a.plan;
      }
      if (a.kind == Kind::kSendPath || a.kind == Kind::kRetraceHome) last_path = a.path_id;
    }
    return last;
  }
  void applyAll(const std::vector<Event>& events) {
    for (const Event& e : events) apply(e);
  }

  sv::MissionStateMachine m;
  sv::StepResult last;
  std::uint64_t last_request = 0;
  sv::PlanRequest last_plan;
  std::uint64_t last_path = 0;
};

std::vector<Kind> kinds(const sv::StepResult& r) {
  std::vector<Kind> k;
  for (const auto& a : r.actions) k.push_back(a.kind);
  return k;
}

std::string describe(const std::vector<Kind>& k) {
  std::string s = "[";
  for (Kind x : k) s += std::string(sv::toString(x)) + " ";
  return s + "]";
}

// A copy: status() returns a snapshot by value.
std::optional<sv::SemanticStatus> findSemantic(const sv::MissionStatus& s, sv::SemanticId id) {
  for (const auto& x : s.semantics) {
    if (x.id == id) return x;
  }
  return std::nullopt;
}

// Named starting states; each is reached by a short, fixed script. The robot starts at home
// (0,0,0) and then sits at (2,0,0) so that return home has somewhere to go.
enum class Start {
  kFresh,
  kIdle,
  kExplorePlanning,
  kExploreFlying,
  kHolePlanning,
  kHoleFlying,
  kInspectionPlanning,
  kInspectionFlying,
  kPaused,
  kHold,
  kReturnHomePlanning,
  kReturnHomeFlying,
  kDone,
  kAborted,
};

const sv::Vec3 kS1{10.0, 0.0, 0.0};
const sv::Vec3 kS2{-20.0, 0.0, 0.0};

std::vector<Event> script(Start s) {
  std::vector<Event> e;
  auto add = [&](std::vector<Event> more) { e.insert(e.end(), more.begin(), more.end()); };
  switch (s) {
    case Start::kFresh: return e;
    case Start::kIdle:
      return {hb(0, Service::kPlanner, Liveness::kAlive), hb(0, Service::kMapping, Liveness::kAlive),
              hb(0, Service::kVehicle, Liveness::kAlive), pos(0, 0.0)};
    case Start::kExplorePlanning:
      add(script(Start::kIdle));
      add({cmd(0, Command::kStart), pos(0, 2.0)});
      return e;
    case Start::kExploreFlying:
      add(script(Start::kExplorePlanning));
      add({plan(1, PlanStatus::kFound, 5.0)});  // path deadline 1 + 5*3 + 10 = 26
      return e;
    case Start::kHolePlanning:
      add(script(Start::kExplorePlanning));
      add({sem(0.5, 1, kS1, 2), plan(1, PlanStatus::kFound, 30.0), path(21)});  // T_e elapsed at 20
      return e;
    case Start::kHoleFlying:
      add(script(Start::kHolePlanning));
      add({plan(22, PlanStatus::kFound, 5.0)});
      return e;
    case Start::kInspectionPlanning:
      add(script(Start::kExplorePlanning));
      add({sem(0.5, 1, kS1, 0), plan(1, PlanStatus::kFound, 30.0), path(21)});
      return e;
    case Start::kInspectionFlying:
      add(script(Start::kInspectionPlanning));
      add({plan(22, PlanStatus::kFound, 10.0)});
      return e;
    case Start::kPaused:
      add(script(Start::kExploreFlying));
      add({cmd(2, Command::kPause)});
      return e;
    case Start::kHold:
      add(script(Start::kExploreFlying));
      add({hb(2, Service::kPlanner, Liveness::kLost)});
      return e;
    case Start::kReturnHomePlanning:
      add(script(Start::kExploreFlying));
      add({cmd(2, Command::kReturnHome)});
      return e;
    case Start::kReturnHomeFlying:
      add(script(Start::kReturnHomePlanning));
      add({plan(3, PlanStatus::kFound, 2.0)});
      return e;
    case Start::kDone:
      add(script(Start::kReturnHomeFlying));
      add({path(5)});
      return e;
    case Start::kAborted:
      add(script(Start::kExploreFlying));
      add({cmd(2, Command::kAbort)});
      return e;
  }
  return e;
}

struct Row {
  const char* name;
  Start from;
  std::vector<Event> events;
  Mode expected_mode;
  std::vector<Kind> expected_actions;  // of the last event
  bool accepted = true;                // of the last event
  std::optional<Behaviour> requested = std::nullopt;  // behaviour of the last request, if one was made
  std::function<void(const Harness&)> check = nullptr;
  std::function<void(sv::Params&)> tune = nullptr;
};

auto failuresAre(std::uint32_t n) {
  return [n](const Harness& h) { EXPECT_EQ(h.m.status().consecutive_failures, n); };
}
auto phaseOfS1Is(SemanticPhase p) {
  return [p](const Harness& h) {
    const auto s = findSemantic(h.m.status(), 1);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->phase, p) << sv::toString(s->phase) << ": " << s->last_reason;
  };
}
auto activeIs(sv::SemanticId id) {
  return [id](const Harness& h) { EXPECT_EQ(h.m.status().active_semantic, id); };
}

const std::vector<Row>& rows() {
  using K = Kind;
  static const std::vector<Row> table = {
      // --- idle / start
      {"start_from_idle_requests_exploration", Start::kIdle, {cmd(0.1, Command::kStart)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration},
      {"start_rejected_without_heartbeats", Start::kFresh, {pos(0, 0), cmd(0.1, Command::kStart)}, Mode::kIdle, {},
       false},
      {"start_rejected_without_position", Start::kFresh,
       {hb(0, Service::kPlanner, Liveness::kAlive), hb(0, Service::kMapping, Liveness::kAlive),
        hb(0, Service::kVehicle, Liveness::kAlive), cmd(0.1, Command::kStart)},
       Mode::kIdle, {}, false},
      {"start_rejected_with_one_service_lost", Start::kIdle,
       {hb(0.1, Service::kMapping, Liveness::kLost), cmd(0.2, Command::kStart)}, Mode::kIdle, {}, false},
      {"pause_rejected_in_idle", Start::kIdle, {cmd(0.1, Command::kPause)}, Mode::kIdle, {}, false},
      {"resume_rejected_in_idle", Start::kIdle, {cmd(0.1, Command::kResume)}, Mode::kIdle, {}, false},
      {"abort_rejected_in_idle", Start::kIdle, {cmd(0.1, Command::kAbort)}, Mode::kIdle, {}, false},
      {"return_home_rejected_in_idle", Start::kIdle, {cmd(0.1, Command::kReturnHome)}, Mode::kIdle, {}, false},
      {"start_twice_rejected", Start::kExplorePlanning, {cmd(0.5, Command::kStart)}, Mode::kExploration, {}, false},

      // --- exploration, waiting for the planner
      {"exploration_found_sends_path", Start::kExplorePlanning, {plan(1, PlanStatus::kFound)}, Mode::kExploration,
       {K::kSendPath}},
      {"exploration_no_path_is_a_failure", Start::kExplorePlanning, {plan(1, PlanStatus::kNoPath)},
       Mode::kExploration, {}, true, std::nullopt, failuresAre(1)},
      {"exploration_no_path_retries_after_delay", Start::kExplorePlanning,
       {plan(1, PlanStatus::kNoPath), tick(1.9)}, Mode::kExploration, {}},
      {"exploration_no_path_retry_request", Start::kExplorePlanning, {plan(1, PlanStatus::kNoPath), tick(2.0)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration, failuresAre(1)},
      {"exploration_planner_timeout_is_a_failure", Start::kExplorePlanning, {tick(4.9), tick(5.0)},
       Mode::kExploration, {}, true, std::nullopt,
       [](const Harness& h) {
         EXPECT_EQ(h.m.status().counters.planner_timeouts, 1u);
         EXPECT_EQ(h.m.status().consecutive_failures, 1u);
         EXPECT_FALSE(h.m.status().plan_outstanding);
       }},
      {"exploration_replans_after_planner_timeout", Start::kExplorePlanning, {tick(5.0), tick(6.0)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration},
      {"late_result_after_timeout_is_stale", Start::kExplorePlanning, {tick(5.0), plan(5.5, PlanStatus::kFound)},
       Mode::kExploration, {}, false},
      {"exploration_gives_up_after_three_failures_and_returns_home", Start::kExplorePlanning,
       {plan(1, PlanStatus::kNoPath), tick(2), plan(2.5, PlanStatus::kTimedOut), tick(3.5),
        plan(4, PlanStatus::kInvalid)},
       Mode::kReturnHome, {K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"exploration_gives_up_after_three_timeouts_into_pending_hole_coverage", Start::kExplorePlanning,
       {sem(0.5, 1, kS1, 2), tick(5), tick(6), tick(11), tick(12), tick(17)}, Mode::kHoleCoverage,
       {K::kRequestPlan}, true, Behaviour::kHoleCoverage, activeIs(1)},
      {"exploration_no_gain_nothing_pending_returns_home", Start::kExplorePlanning, {plan(1, PlanStatus::kNoGain)},
       Mode::kReturnHome, {K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"exploration_no_gain_with_holes_pending_goes_hole_coverage", Start::kExplorePlanning,
       {sem(0.5, 1, kS1, 2), plan(1, PlanStatus::kNoGain)}, Mode::kHoleCoverage, {K::kRequestPlan}, true,
       Behaviour::kHoleCoverage, activeIs(1)},
      {"exploration_no_gain_with_inspection_pending_goes_inspection", Start::kExplorePlanning,
       {sem(0.5, 1, kS1, 0), plan(1, PlanStatus::kNoGain)}, Mode::kInspection, {K::kRequestPlan}, true,
       Behaviour::kInspection, activeIs(1)},
      {"exploration_no_gain_tiny_semantic_is_not_worth_it", Start::kExplorePlanning,
       {sem(0.5, 1, kS1, 2, 0.1, 5), plan(1, PlanStatus::kNoGain)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome},
      {"exploration_map_not_ready_retries_without_failure", Start::kExplorePlanning,
       {plan(1, PlanStatus::kMapNotReady)}, Mode::kExploration, {}, true, std::nullopt, failuresAre(0)},
      {"exploration_map_not_ready_retry_request", Start::kExplorePlanning,
       {plan(1, PlanStatus::kMapNotReady), tick(2)}, Mode::kExploration, {K::kRequestPlan}, true,
       Behaviour::kExploration},
      {"exploration_map_not_ready_too_long_is_a_failure", Start::kExplorePlanning,
       {plan(1, PlanStatus::kMapNotReady), tick(2), plan(2.5, PlanStatus::kMapNotReady), tick(3.5),
        plan(11, PlanStatus::kMapNotReady)},
       Mode::kExploration, {}, true, std::nullopt, failuresAre(1)},
      {"exploration_result_with_unknown_id_rejected", Start::kExplorePlanning, {planId(1, 99)}, Mode::kExploration,
       {}, false},
      {"exploration_found_with_nan_cost_is_a_failure", Start::kExplorePlanning,
       {plan(1, PlanStatus::kFound, std::numeric_limits<double>::quiet_NaN())}, Mode::kExploration, {}, true,
       std::nullopt, failuresAre(1)},

      // --- exploration, flying
      {"exploration_arrived_before_te_replans_exploration", Start::kExploreFlying, {path(6)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration},
      {"te_elapsing_mid_path_does_not_switch", Start::kExploreFlying, {sem(3, 1, kS1, 2), tick(21)},
       Mode::kExploration, {}},
      {"te_elapsed_switch_happens_when_segment_arrives", Start::kExploreFlying, {sem(3, 1, kS1, 2), path(21)},
       Mode::kHoleCoverage, {K::kRequestPlan}, true, Behaviour::kHoleCoverage,
       [](const Harness& h) {
         EXPECT_EQ(h.last_plan.semantic, 1);
         EXPECT_DOUBLE_EQ(h.last_plan.behaviour_time_left_s, 30.0);  // full T_hc
       }},
      {"te_elapsed_nothing_pending_keeps_exploring", Start::kExploreFlying, {path(21)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration},
      {"exploration_path_rejected_is_a_failure", Start::kExploreFlying, {path(2, PathProgress::kRejected)},
       Mode::kExploration, {}, true, std::nullopt, failuresAre(1)},
      {"exploration_replans_after_rejection", Start::kExploreFlying, {path(2, PathProgress::kRejected), tick(3)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration},
      {"exploration_path_watchdog_holds", Start::kExploreFlying, {tick(25.9), tick(26)}, Mode::kExploration,
       {K::kHold}, true, std::nullopt,
       [](const Harness& h) {
         EXPECT_EQ(h.m.status().counters.path_timeouts, 1u);
         EXPECT_EQ(h.m.status().consecutive_failures, 1u);
       }},
      {"arrival_with_unknown_path_id_rejected", Start::kExploreFlying, {pathId(2, 77)}, Mode::kExploration, {},
       false},
      {"pause_while_flying_holds", Start::kExploreFlying, {cmd(2, Command::kPause)}, Mode::kPaused, {K::kHold}},
      {"planner_lost_while_flying_holds", Start::kExploreFlying, {hb(2, Service::kPlanner, Liveness::kLost)},
       Mode::kHold, {K::kHold}},
      {"vehicle_lost_while_flying_holds", Start::kExploreFlying, {hb(2, Service::kVehicle, Liveness::kLost)},
       Mode::kHold, {K::kHold}},
      {"return_home_command_while_flying", Start::kExploreFlying, {cmd(2, Command::kReturnHome)}, Mode::kReturnHome,
       {K::kHold, K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"abort_while_flying", Start::kExploreFlying, {cmd(2, Command::kAbort)}, Mode::kAborted,
       {K::kHold, K::kMissionAborted}},
      {"budget_not_yet_reached", Start::kExploreFlying, {tick(27.9)}, Mode::kExploration, {}, true, std::nullopt,
       nullptr, [](sv::Params& p) {
         p.mission_time_budget_s = 60.0;  // trigger at left <= 2 m / 1 m/s + 30 s, i.e. t >= 28
         p.path_timeout_margin_s = 100.0;
       }},
      {"budget_reached_returns_home_mid_path", Start::kExploreFlying, {tick(28)}, Mode::kReturnHome,
       {K::kHold, K::kRequestPlan}, true, Behaviour::kReturnHome,
       [](const Harness& h) { EXPECT_NE(h.m.status().end_reason.find("time budget"), std::string::npos); },
       [](sv::Params& p) {
         p.mission_time_budget_s = 60.0;
         p.path_timeout_margin_s = 100.0;
       }},
      {"planner_time_to_home_estimate_triggers_return_home", Start::kExploreFlying, {tth(2, 980)},
       Mode::kReturnHome, {K::kHold, K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"stale_time_to_home_estimate_is_ignored", Start::kExplorePlanning,
       {plan(0.5, PlanStatus::kFound, 200.0), tth(1, 960), tick(40)}, Mode::kExploration, {}, true, std::nullopt,
       nullptr, [](sv::Params& p) { p.time_to_home_max_age_s = 30.0; }},

      // --- hole coverage
      {"hole_no_path_ends_semantic_and_goes_inspection", Start::kHolePlanning, {plan(22, PlanStatus::kNoPath)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection, phaseOfS1Is(SemanticPhase::kInspection)},
      {"hole_no_gain_ends_semantic_and_goes_inspection", Start::kHolePlanning, {plan(22, PlanStatus::kNoGain)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection},
      {"hole_timed_out_is_a_failure", Start::kHolePlanning, {plan(22, PlanStatus::kTimedOut)}, Mode::kHoleCoverage,
       {}, true, std::nullopt, failuresAre(1)},
      {"hole_gives_up_after_three_failures", Start::kHolePlanning,
       {plan(22, PlanStatus::kTimedOut), tick(23), plan(24, PlanStatus::kTimedOut), tick(25), tick(30)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection},
      {"hole_arrived_with_holes_left_continues", Start::kHoleFlying, {path(27)}, Mode::kHoleCoverage,
       {K::kRequestPlan}, true, Behaviour::kHoleCoverage, phaseOfS1Is(SemanticPhase::kHoleCoverage)},
      {"hole_arrived_no_holes_left_goes_inspection", Start::kHoleFlying, {sem(25, 1, kS1, 0), path(27)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection},
      {"hole_tc_spent_goes_inspection_after_segment", Start::kHolePlanning,
       {plan(22, PlanStatus::kFound, 20.0), tick(51.5), path(52)}, Mode::kInspection, {K::kRequestPlan}, true,
       Behaviour::kInspection,
       [](const Harness& h) {
         const auto s = findSemantic(h.m.status(), 1);
         ASSERT_TRUE(s.has_value());
         EXPECT_NEAR(s->hole_coverage_time_s, 31.0, 1e-9);
         EXPECT_NE(s->last_reason.find("inspection"), std::string::npos);
       }},
      {"hole_path_rejected_is_a_failure", Start::kHoleFlying, {path(23, PathProgress::kRejected)},
       Mode::kHoleCoverage, {}, true, std::nullopt, failuresAre(1)},
      {"hole_next_semantic_with_holes_before_inspection", Start::kHolePlanning,
       {sem(21.5, 2, kS2, 3), plan(22, PlanStatus::kNoGain)}, Mode::kHoleCoverage, {K::kRequestPlan}, true,
       Behaviour::kHoleCoverage, activeIs(2)},

      // --- inspection
      {"inspection_no_gain_marks_inspected_and_explores", Start::kInspectionPlanning,
       {plan(22, PlanStatus::kNoGain)}, Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration,
       phaseOfS1Is(SemanticPhase::kInspected)},
      {"inspection_no_path_is_a_failure", Start::kInspectionPlanning, {plan(22, PlanStatus::kNoPath)},
       Mode::kInspection, {}, true, std::nullopt, failuresAre(1)},
      {"inspection_defers_after_three_failures", Start::kInspectionPlanning,
       {plan(22, PlanStatus::kNoPath), tick(23), plan(24, PlanStatus::kNoPath), tick(25),
        plan(26, PlanStatus::kNoPath)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection,
       phaseOfS1Is(SemanticPhase::kInspection)},  // the only semantic: retried at once
      {"inspection_gives_up_after_three_more_failures", Start::kInspectionPlanning,
       {plan(22, PlanStatus::kNoPath), tick(23), plan(24, PlanStatus::kNoPath), tick(25),
        plan(26, PlanStatus::kNoPath), plan(27, PlanStatus::kNoPath), tick(28), plan(29, PlanStatus::kNoPath),
        tick(30), plan(31, PlanStatus::kNoPath)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration,
       phaseOfS1Is(SemanticPhase::kInspected)},
      {"inspection_tour_flown_marks_inspected", Start::kInspectionFlying, {path(32)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration, phaseOfS1Is(SemanticPhase::kInspected)},
      {"new_semantic_with_holes_waits_for_tour", Start::kInspectionFlying, {sem(25, 2, kS2, 3)}, Mode::kInspection,
       {}},
      {"new_semantic_with_holes_interrupts_after_tour", Start::kInspectionFlying, {sem(25, 2, kS2, 3), path(32)},
       Mode::kHoleCoverage, {K::kRequestPlan}, true, Behaviour::kHoleCoverage, activeIs(2)},
      {"new_semantic_without_holes_inspected_next", Start::kInspectionFlying, {sem(25, 2, kS2, 0), path(32)},
       Mode::kInspection, {K::kRequestPlan}, true, Behaviour::kInspection, activeIs(2)},
      {"inspection_path_rejected_is_a_failure", Start::kInspectionFlying, {path(23, PathProgress::kRejected)},
       Mode::kInspection, {}, true, std::nullopt, failuresAre(1)},

      // --- pause
      {"resume_replans_current_behaviour", Start::kPaused, {cmd(5, Command::kResume)}, Mode::kExploration,
       {K::kRequestPlan}, true, Behaviour::kExploration},
      {"pause_twice_rejected", Start::kPaused, {cmd(3, Command::kPause)}, Mode::kPaused, {}, false},
      {"abort_while_paused", Start::kPaused, {cmd(3, Command::kAbort)}, Mode::kAborted,
       {K::kHold, K::kMissionAborted}},
      {"return_home_while_paused", Start::kPaused, {cmd(3, Command::kReturnHome)}, Mode::kReturnHome,
       {K::kRequestPlan}, true, Behaviour::kReturnHome},
      {"heartbeat_timeout_while_paused_returns_home", Start::kPaused,
       {hb(3, Service::kPlanner, Liveness::kLost), tick(13)}, Mode::kReturnHome, {K::kRetraceHome}},
      {"budget_overrides_pause", Start::kPaused, {tick(28)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome, nullptr, [](sv::Params& p) { p.mission_time_budget_s = 60.0; }},

      // --- hold (heartbeats)
      {"heartbeat_back_within_timeout_resumes", Start::kHold, {hb(5, Service::kPlanner, Liveness::kAlive)},
       Mode::kExploration, {K::kRequestPlan}, true, Behaviour::kExploration},
      {"hold_before_timeout_stays", Start::kHold, {tick(11.9)}, Mode::kHold, {}},
      {"hold_timeout_with_planner_lost_retraces_home", Start::kHold, {tick(12)}, Mode::kReturnHome,
       {K::kRetraceHome}},
      {"hold_timeout_with_vehicle_lost_plans_home", Start::kExploreFlying,
       {hb(2, Service::kVehicle, Liveness::kLost), tick(12)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome},
      {"pause_in_hold_then_resume_is_still_hold", Start::kHold, {cmd(3, Command::kPause), cmd(4, Command::kResume)},
       Mode::kHold, {}},
      {"resume_in_hold_rejected", Start::kHold, {cmd(3, Command::kResume)}, Mode::kHold, {}, false},
      {"second_service_lost_keeps_hold_until_both_back", Start::kHold,
       {hb(3, Service::kMapping, Liveness::kLost), hb(4, Service::kPlanner, Liveness::kAlive)}, Mode::kHold, {}},
      {"result_arriving_in_hold_is_discarded", Start::kExplorePlanning,
       {hb(0.5, Service::kMapping, Liveness::kLost), plan(1, PlanStatus::kFound)}, Mode::kHold, {}, true,
       std::nullopt, [](const Harness& h) { EXPECT_EQ(h.m.status().counters.discarded_results, 1u); }},

      // --- return home
      {"return_home_found_sends_path", Start::kReturnHomePlanning, {plan(3, PlanStatus::kFound)},
       Mode::kReturnHome, {K::kSendPath}},
      {"return_home_no_gain_is_done", Start::kReturnHomePlanning, {plan(3, PlanStatus::kNoGain)}, Mode::kDone,
       {K::kMissionDone}},
      {"return_home_planning_fails_three_times_then_retraces", Start::kReturnHomePlanning,
       {plan(3, PlanStatus::kNoPath), tick(4), plan(4.5, PlanStatus::kNoPath), tick(5.5),
        plan(6, PlanStatus::kNoPath)},
       Mode::kReturnHome, {K::kRetraceHome}},
      {"return_home_planner_timeout_is_a_failure", Start::kReturnHomePlanning, {tick(7)}, Mode::kReturnHome, {},
       true, std::nullopt, failuresAre(1)},
      {"return_home_arrived_is_done", Start::kReturnHomeFlying, {path(5)}, Mode::kDone, {K::kMissionDone}},
      {"return_home_ignores_planner_loss_while_flying", Start::kReturnHomeFlying,
       {hb(4, Service::kPlanner, Liveness::kLost)}, Mode::kReturnHome, {}},
      {"return_home_path_rejected_is_a_failure", Start::kReturnHomeFlying, {path(4, PathProgress::kRejected)},
       Mode::kReturnHome, {}, true, std::nullopt, failuresAre(1)},
      {"return_home_replans_after_rejection", Start::kReturnHomeFlying,
       {path(4, PathProgress::kRejected), tick(5)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome},
      {"return_home_twice_rejected", Start::kReturnHomeFlying, {cmd(4, Command::kReturnHome)}, Mode::kReturnHome,
       {}, false},
      {"pause_in_return_home_then_resume_replans", Start::kReturnHomeFlying,
       {cmd(4, Command::kPause), cmd(5, Command::kResume)}, Mode::kReturnHome, {K::kRequestPlan}, true,
       Behaviour::kReturnHome},
      {"reaching_home_while_planning_is_done", Start::kReturnHomePlanning, {pos(3, 0.1)}, Mode::kDone,
       {K::kMissionDone}},
      {"retrace_arrived_is_done", Start::kHold, {tick(12), path(20)}, Mode::kDone, {K::kMissionDone}},
      {"retrace_rejected_three_times_aborts", Start::kHold,
       {tick(12), path(13, PathProgress::kRejected), tick(14), path(15, PathProgress::kRejected), tick(16),
        path(17, PathProgress::kRejected)},
       Mode::kAborted, {K::kHold, K::kMissionAborted}},

      // --- terminal states and bad input
      {"start_after_done_rejected", Start::kDone, {cmd(6, Command::kStart)}, Mode::kDone, {}, false},
      {"pause_after_done_rejected", Start::kDone, {cmd(6, Command::kPause)}, Mode::kDone, {}, false},
      {"resume_after_abort_rejected", Start::kAborted, {cmd(3, Command::kResume)}, Mode::kAborted, {}, false},
      {"abort_after_abort_rejected", Start::kAborted, {cmd(3, Command::kAbort)}, Mode::kAborted, {}, false},
      {"events_after_abort_produce_nothing", Start::kAborted, {plan(3, PlanStatus::kFound), tick(100)},
       Mode::kAborted, {}},
      {"nan_time_rejected", Start::kExploreFlying, {tick(std::numeric_limits<double>::quiet_NaN())},
       Mode::kExploration, {}, false},
      {"time_going_backwards_rejected", Start::kExploreFlying, {tick(0.5)}, Mode::kExploration, {}, false},
      {"semantic_id_zero_rejected", Start::kExploreFlying, {sem(2, 0, kS1, 1)}, Mode::kExploration, {}, false},
      {"semantic_share_out_of_range_rejected", Start::kExploreFlying, {sem(2, 1, kS1, 1, 1.5)}, Mode::kExploration,
       {}, false},
      {"semantic_nan_centroid_rejected", Start::kExploreFlying,
       {sem(2, 1, {std::numeric_limits<double>::quiet_NaN(), 0, 0}, 1)}, Mode::kExploration, {}, false},
      {"position_inf_rejected", Start::kExploreFlying, {pos(2, std::numeric_limits<double>::infinity())},
       Mode::kExploration, {}, false},
      {"negative_time_to_home_rejected", Start::kExploreFlying, {tth(2, -1)}, Mode::kExploration, {}, false},
  };
  return table;
}

// Rows print as their names in failure messages.
void PrintTo(const Row& row, std::ostream* os) { *os << row.name; }

class TransitionTable : public ::testing::TestWithParam<Row> {};

TEST_P(TransitionTable, Row) {
  const Row& row = GetParam();
  sv::Params params = testParams();
  if (row.tune) row.tune(params);
  Harness h(params);
  h.applyAll(script(row.from));
  ASSERT_FALSE(row.events.empty());
  h.applyAll(row.events);
  EXPECT_EQ(h.m.mode(), row.expected_mode) << "got " << sv::toString(h.m.mode());
  EXPECT_EQ(kinds(h.last), row.expected_actions) << "got " << describe(kinds(h.last));
  EXPECT_EQ(h.last.accepted, row.accepted) << h.last.rejection;
  if (!row.accepted) {
    EXPECT_FALSE(h.last.rejection.empty());
  }
  if (row.requested) {
    bool found = false;
    for (const auto& a : h.last.actions) {
      if (a.kind == Kind::kRequestPlan) {
        EXPECT_EQ(a.plan.behaviour, *row.requested) << sv::toString(a.plan.behaviour);
        EXPECT_DOUBLE_EQ(a.plan.planning_time_budget_s, params.planning_time_budget_s);
        found = true;
      }
    }
    EXPECT_TRUE(found);
  }
  if (row.check) row.check(h);
}

INSTANTIATE_TEST_SUITE_P(Supervisor, TransitionTable, ::testing::ValuesIn(rows()),
                         [](const ::testing::TestParamInfo<Row>& row_info) { return std::string(row_info.param.name); });

// The scripted starting states themselves are what their names say.
TEST(StartStates, AreWhatTheySay) {
  const std::vector<std::pair<Start, Mode>> expected = {
      {Start::kIdle, Mode::kIdle},
      {Start::kExplorePlanning, Mode::kExploration},
      {Start::kExploreFlying, Mode::kExploration},
      {Start::kHolePlanning, Mode::kHoleCoverage},
      {Start::kHoleFlying, Mode::kHoleCoverage},
      {Start::kInspectionPlanning, Mode::kInspection},
      {Start::kInspectionFlying, Mode::kInspection},
      {Start::kPaused, Mode::kPaused},
      {Start::kHold, Mode::kHold},
      {Start::kReturnHomePlanning, Mode::kReturnHome},
      {Start::kReturnHomeFlying, Mode::kReturnHome},
      {Start::kDone, Mode::kDone},
      {Start::kAborted, Mode::kAborted},
  };
  for (const auto& [start, mode] : expected) {
    Harness h;
    h.applyAll(script(start));
    EXPECT_EQ(h.m.mode(), mode) << static_cast<int>(start);
    const auto s = h.m.status();
    const bool planning = start == Start::kExplorePlanning || start == Start::kHolePlanning ||
                          start == Start::kInspectionPlanning || start == Start::kReturnHomePlanning;
    const bool flying = start == Start::kExploreFlying || start == Start::kHoleFlying ||
                        start == Start::kInspectionFlying || start == Start::kReturnHomeFlying;
    EXPECT_EQ(s.plan_outstanding, planning) << static_cast<int>(start);
    EXPECT_EQ(s.path_active, flying) << static_cast<int>(start);
  }
}

TEST(Params, DefaultsAreValid) { EXPECT_NO_THROW(sv::Params{}.validate()); }

TEST(Params, BadValuesNameTheField) {
  struct Bad {
    const char* field;
    std::function<void(sv::Params&)> spoil;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Bad> bad = {
      {"exploration_time_s", [](sv::Params& p) { p.exploration_time_s = -1; }},
      {"hole_coverage_time_s", [](sv::Params& p) { p.hole_coverage_time_s = 0; }},
      {"mission_time_budget_s", [nan](sv::Params& p) { p.mission_time_budget_s = nan; }},
      {"return_home_reserve_s", [](sv::Params& p) { p.return_home_reserve_s = -5; }},
      {"homing_speed_mps", [](sv::Params& p) { p.homing_speed_mps = 0; }},
      {"hold_timeout_s", [](sv::Params& p) { p.hold_timeout_s = std::numeric_limits<double>::infinity(); }},
      {"planner_timeout_s", [](sv::Params& p) { p.planner_timeout_s = 0; }},
      {"planning_time_budget_s", [](sv::Params& p) { p.planning_time_budget_s = p.planner_timeout_s; }},
      {"max_consecutive_failures", [](sv::Params& p) { p.max_consecutive_failures = 0; }},
      {"path_timeout_factor", [](sv::Params& p) { p.path_timeout_factor = 0.5; }},
      {"inspected_share_complete", [](sv::Params& p) { p.inspected_share_complete = 1.5; }},
      {"reopen_face_growth", [nan](sv::Params& p) { p.reopen_face_growth = nan; }},
      {"max_timeline_entries", [](sv::Params& p) { p.max_timeline_entries = 0; }},
      {"mesh_wait_s", [](sv::Params& p) { p.mesh_wait_s = -1; }},
  };
  for (const Bad& b : bad) {
    sv::Params p;
    b.spoil(p);
    try {
      p.validate();
      ADD_FAILURE() << b.field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(b.field), std::string::npos) << e.what();
    }
    EXPECT_THROW(sv::MissionStateMachine{p}, std::invalid_argument) << b.field;
  }
}

TEST(Timers, PauseFreezesExplorationTimer) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(tick(10));
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 10.0);
  h.apply(cmd(10, Command::kPause));
  h.apply(tick(400));
  EXPECT_EQ(h.m.mode(), Mode::kPaused);
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 10.0);
  EXPECT_DOUBLE_EQ(h.m.status().mission_time_s, 400.0);  // the mission clock keeps running
  h.apply(cmd(400, Command::kResume));
  h.apply(tick(405));
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 5.0);
}

TEST(Timers, PauseFreezesHoleCoverageTimerOfTheSemantic) {
  Harness h;
  h.applyAll(script(Start::kHoleFlying));  // hole coverage of S1 since t = 21
  h.apply(cmd(26, Command::kPause));
  h.apply(tick(300));
  h.apply(cmd(300, Command::kResume));
  h.apply(tick(304));
  const auto s = findSemantic(h.m.status(), 1);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->hole_coverage_time_s, 9.0, 1e-9);  // 21..26 and 300..304
  EXPECT_NEAR(h.m.status().behaviour_time_left_s, 21.0, 1e-9);
}

TEST(Timers, HoldFreezesTimersAndRecoveryResumes) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(hb(4, Service::kMapping, Liveness::kLost));
  EXPECT_EQ(h.m.mode(), Mode::kHold);
  h.apply(tick(12));
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 16.0);
  h.apply(hb(13.5, Service::kMapping, Liveness::kAlive));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(kinds(h.last), (std::vector<Kind>{Kind::kRequestPlan}));
  const auto& tl = h.m.timeline();
  ASSERT_GE(tl.size(), 3u);
  EXPECT_EQ(tl[tl.size() - 2].mode, Mode::kHold);
  EXPECT_DOUBLE_EQ(tl[tl.size() - 2].time_s, 4.0);
  EXPECT_NE(tl[tl.size() - 2].reason.find("mapping"), std::string::npos);
  EXPECT_EQ(tl.back().mode, Mode::kExploration);
  EXPECT_DOUBLE_EQ(tl.back().time_s, 13.5);
}

TEST(Timers, HoldTimeoutCountsFromTheLossNotFromTheLastCall) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(hb(3, Service::kVehicle, Liveness::kLost));
  h.apply(tick(100));  // one late tick, long after the timeout
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome);
  ASSERT_FALSE(h.m.timeline().empty());
  EXPECT_NE(h.m.timeline().back().reason.find("vehicle heartbeat lost"), std::string::npos);
}

TEST(PlanRequests, OnlyOneOutstandingWhenSwitchingToReturnHome) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));
  const std::uint64_t exploration_request = h.last_request;
  h.apply(cmd(1, Command::kReturnHome));
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome);
  EXPECT_TRUE(kinds(h.last).empty());  // waits for the outstanding exploration request
  h.apply(plan(2, PlanStatus::kFound));  // its answer is discarded ...
  EXPECT_EQ(kinds(h.last), (std::vector<Kind>{Kind::kRequestPlan}));  // ... and return home is planned
  EXPECT_EQ(h.last_plan.behaviour, Behaviour::kReturnHome);
  EXPECT_NE(h.last_request, exploration_request);
  EXPECT_EQ(h.m.status().counters.discarded_results, 1u);
}

TEST(PlanRequests, ReturnHomeDoesNotWaitLongerThanThePlannerTimeout) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));  // request sent at t = 0
  h.apply(cmd(1, Command::kReturnHome));
  h.apply(tick(4.9));
  EXPECT_TRUE(kinds(h.last).empty());
  h.apply(tick(5.0));
  EXPECT_EQ(kinds(h.last), (std::vector<Kind>{Kind::kRequestPlan}));
  EXPECT_EQ(h.m.status().consecutive_failures, 0u);  // the superseded timeout is not a failure
}

TEST(PlanRequests, CarryBudgets) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(path(6));
  EXPECT_DOUBLE_EQ(h.last_plan.behaviour_time_left_s, 14.0);
  EXPECT_DOUBLE_EQ(h.last_plan.mission_time_left_s, 994.0);
  EXPECT_EQ(h.last_plan.semantic, 0);
}

TEST(Semantics, ClosestFirstForHolesThenForInspection) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));
  h.apply(sem(0.2, 1, {30, 0, 0}, 1));
  h.apply(sem(0.2, 2, {5, 0, 0}, 1));
  h.apply(sem(0.2, 3, {12, 0, 0}, 0));
  h.apply(sem(0.2, 4, {3, 0, 0}, 0));
  h.apply(plan(1, PlanStatus::kNoGain));  // robot at (2,0,0)
  std::vector<std::pair<Mode, sv::SemanticId>> order;
  for (int i = 0; i < 6 && h.m.mode() != Mode::kExploration; ++i) {
    order.emplace_back(h.m.mode(), h.m.status().active_semantic);
    h.apply(plan(2.0 + i, PlanStatus::kNoGain));
  }
  const std::vector<std::pair<Mode, sv::SemanticId>> expected = {
      {Mode::kHoleCoverage, 2}, {Mode::kHoleCoverage, 1}, {Mode::kInspection, 4},
      {Mode::kInspection, 2},   {Mode::kInspection, 3},   {Mode::kInspection, 1}};
  EXPECT_EQ(order, expected);
  for (const auto& s : h.m.status().semantics) EXPECT_EQ(s.phase, SemanticPhase::kInspected) << s.id;
}

TEST(Semantics, InspectedShareReachedWithoutTourIsSettled) {
  Harness h;
  h.applyAll(script(Start::kExploreFlying));
  h.apply(sem(2, 1, kS1, 0, 0.99));
  const auto s = findSemantic(h.m.status(), 1);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->phase, SemanticPhase::kInspected);
  h.apply(path(21));  // T_e elapsed, but nothing is pending
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
}

TEST(Semantics, FinishedSemanticReopensWhenItsMeshGrows) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(path(32));
  ASSERT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  h.apply(sem(33, 1, kS1, 0, 0.7, 120));  // +20 %: below the 25 % threshold
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  h.apply(sem(34, 1, kS1, 2, 0.6, 125));  // +25 %: reopened, with holes
  const auto s = findSemantic(h.m.status(), 1);
  EXPECT_EQ(s->phase, SemanticPhase::kDetected);
  EXPECT_EQ(s->reopen_count, 1u);
  // Exploration started at 32; after T_e the reopened semantic gets hole coverage again.
  h.apply(plan(35, PlanStatus::kFound, 20));
  h.apply(path(53));
  EXPECT_EQ(h.m.mode(), Mode::kHoleCoverage);
  EXPECT_EQ(h.m.status().active_semantic, 1);
  EXPECT_DOUBLE_EQ(h.m.status().behaviour_time_left_s, 30.0);  // a fresh T_hc
}

TEST(Semantics, ReopenCanBeDisabled) {
  sv::Params p = testParams();
  p.reopen_face_growth = 0.0;
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(path(32));
  h.apply(sem(33, 1, kS1, 2, 0.5, 1000));
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
}

TEST(Inspection, AnotherTourWhileToursGainUpToTheLimit) {
  sv::Params p = testParams();
  p.max_inspection_passes = 3;
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));  // share 0.1, tour 1 planned at 22
  h.apply(sem(30, 1, kS1, 0, 0.6));
  auto r = h.apply(path(32));                       // +50 %: a second tour
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->inspection_passes, 1u);
  ASSERT_EQ(kinds(r), std::vector<Kind>{Kind::kRequestPlan});
  EXPECT_EQ(r.actions[0].plan.behaviour, Behaviour::kInspection);
  EXPECT_EQ(r.actions[0].plan.semantic, 1);
  h.apply(plan(33, PlanStatus::kFound, 10.0));
  h.apply(sem(40, 1, kS1, 0, 0.9));
  h.apply(path(44));                                // +30 %: a third
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  h.apply(plan(45, PlanStatus::kFound, 10.0));
  h.apply(sem(50, 1, kS1, 0, 0.95));
  h.apply(path(56));                                // the limit: done
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  const auto s = findSemantic(h.m.status(), 1);
  EXPECT_EQ(s->phase, SemanticPhase::kInspected);
  EXPECT_EQ(s->inspection_passes, 3u);
  EXPECT_NE(s->last_reason.find("3 inspection tours"), std::string::npos);
}

TEST(Inspection, ATourThatGainsTooLittleEndsThePasses) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(sem(30, 1, kS1, 0, 0.11));  // +1 %, below min_inspection_pass_gain
  h.apply(path(32));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  EXPECT_NE(findSemantic(h.m.status(), 1)->last_reason.find("gained 1 %"), std::string::npos);
}

TEST(Inspection, AnotherTourWaitsWhenTheTimeLeftIsForTheOthersFirstTours) {
  Harness h;
  h.applyAll(script(Start::kInspectionPlanning));  // semantic 1 (100 faces), inspection requested at 21
  h.apply(sem(21.5, 2, {kS1.x + 30, kS1.y, kS1.z}, 0, 0.0, 100000));  // a huge one waits for its first tour
  h.apply(plan(22, PlanStatus::kFound, 10.0));
  h.apply(sem(30, 1, kS1, 0, 0.6));
  h.apply(path(32));  // +50 %: another tour would be due, but 100000 faces at ~0.2 s each do not fit
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 2);
  const auto s1 = findSemantic(h.m.status(), 1);
  EXPECT_EQ(s1->phase, SemanticPhase::kHolesDone);
  EXPECT_NE(s1->last_reason.find("another tour waits for the other semantics' first"), std::string::npos)
      << s1->last_reason;
  // Semantic 2's tour done, semantic 1 gets its further tours.
  h.apply(plan(33, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 1);
}

TEST(Inspection, AnotherTourIsFlownAtOnceWhenTimeAllowsTheOthersToo) {
  Harness h;
  h.applyAll(script(Start::kInspectionPlanning));
  h.apply(sem(21.5, 2, {kS1.x + 30, kS1.y, kS1.z}, 0, 0.0, 100));  // a small one waits
  h.apply(plan(22, PlanStatus::kFound, 10.0));
  h.apply(sem(30, 1, kS1, 0, 0.6));
  h.apply(path(32));
  EXPECT_EQ(h.m.status().active_semantic, 1);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspection);
  EXPECT_EQ(h.last_plan.semantic, 1);
}

TEST(Inspection, NewHolesComeBeforeAnotherTour) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(sem(30, 1, kS1, 0, 0.6));
  h.apply(sem(31, 2, {5, 0, 0}, 3));  // a new semantic with holes
  h.apply(path(32));
  EXPECT_EQ(h.m.mode(), Mode::kHoleCoverage);
  EXPECT_EQ(h.m.status().active_semantic, 2);
}

TEST(Inspection, AFailedSemanticIsRetriedAfterTheOthers) {
  Harness h;
  h.applyAll(script(Start::kInspectionPlanning));  // semantic 1 at kS1, inspection requested at 21
  h.apply(sem(21.5, 2, {kS1.x + 30, kS1.y, kS1.z}, 0));  // a second one, farther away
  h.applyAll({plan(22, PlanStatus::kNoPath), tick(23), plan(24, PlanStatus::kNoPath), tick(25),
               plan(26, PlanStatus::kNoPath)});
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 2);  // the nearer one waits
  EXPECT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kHolesDone);
  h.apply(plan(27, PlanStatus::kFound, 10.0));
  h.apply(path(40));
  EXPECT_EQ(h.m.status().active_semantic, 1);  // retried last
}

// With time left and nothing else to do, a semantic below target gets residual sweeps (the planner
// asked to search harder), then the mission returns home naming the faces judged unreachable.
TEST(ResidualSweeps, UseTheTimeLeftThenNameTheUnreachableFaces) {
  sv::Params p = testParams();
  p.max_residual_sweeps = 2;
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));     // semantic 1 at 10 %, tour 1 flying
  h.apply(sem(30, 1, kS1, 0, 0.74));
  h.apply(path(32));                                 // another tour is requested (+64 %)
  EXPECT_EQ(h.last_plan.effort, 0u);
  h.apply(planResidual(33, PlanStatus::kNoGain, 40));
  ASSERT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->unreachable_faces, 40u);

  // Exploration has nothing left: a sweep, not home.
  h.apply(plan(34, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 1);
  EXPECT_EQ(h.last_plan.behaviour, Behaviour::kInspection);
  EXPECT_EQ(h.last_plan.effort, 1u);
  auto s = findSemantic(h.m.status(), 1);
  EXPECT_EQ(s->sweeps, 1u);
  EXPECT_NE(s->last_reason.find("residual sweep 1 of 2: 74.0 % inspected"), std::string::npos) << s->last_reason;

  // The sweep finds views for some of them; the tour is flown.
  h.apply(planResidual(35, PlanStatus::kFound, 12, 20.0));
  h.apply(sem(50, 1, kS1, 0, 0.9));
  h.apply(path(56));                                 // +16 %: another tour of the same sweep
  EXPECT_EQ(h.last_plan.effort, 1u);
  h.apply(planResidual(57, PlanStatus::kNoGain, 12));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);

  // The second sweep, the final one, then home.
  h.apply(plan(58, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.last_plan.effort, 2u);
  h.apply(planResidual(59, PlanStatus::kNoGain, 12));
  h.apply(plan(60, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.last_plan.effort, 3u);
  EXPECT_NE(findSemantic(h.m.status(), 1)->last_reason.find("final sweep: 90.0 % inspected"), std::string::npos);
  h.apply(planResidual(61, PlanStatus::kNoGain, 12));
  h.apply(plan(62, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome);
  const std::string why = h.m.status().end_reason;
  EXPECT_NE(why.find("nothing left to explore or inspect"), std::string::npos) << why;
  EXPECT_NE(why.find("semantic 1 at 90.0 % after 2 residual sweeps and the final sweep, 12 of 100 faces judged "
                     "unreachable (no collision-free viewpoint within l_max and theta_max inspects them)"),
            std::string::npos)
      << why;
}

// Found by a default-world mission (seed 1): every sweep failed because the robot could not reach
// the roadmap, and the end reason named only the faces judged unreachable by an earlier plan.
TEST(ResidualSweeps, ASweepGivenUpSaysWhyItsPlansFailed) {
  sv::Params p = testParams();
  p.max_residual_sweeps = 1;
  p.final_sweep = false;
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(sem(30, 1, kS1, 0, 0.74));
  h.apply(path(32));
  h.apply(planResidual(33, PlanStatus::kNoGain, 40));
  h.apply(plan(34, PlanStatus::kNoGain));  // exploration has nothing left: the sweep
  ASSERT_EQ(h.m.mode(), Mode::kInspection);
  const std::string cut_off = "the robot cannot reach the inspection roadmap";
  h.apply(planFailed(35, PlanStatus::kNoPath, cut_off));
  EXPECT_NE(h.m.status().last_event.find("no_path: " + cut_off), std::string::npos) << h.m.status().last_event;
  h.applyAll({tick(37), planFailed(38, PlanStatus::kNoPath, cut_off), tick(40),
              planFailed(41, PlanStatus::kNoPath, "\xff\n\x01" + std::string(5000, 'x') + cut_off), tick(43)});
  h.apply(plan(44, PlanStatus::kNoGain));
  ASSERT_EQ(h.m.mode(), Mode::kReturnHome);
  const std::string why = h.m.status().end_reason;
  EXPECT_NE(why.find("semantic 1 at 74.0 %"), std::string::npos) << why;
  EXPECT_NE(why.find("residual sweep gave up after 3 consecutive failures (the last: inspection plan no_path: ???xxx"),
            std::string::npos)
      << why;
  EXPECT_LT(why.size(), 1000u) << "a planner's reason is bounded";
  for (char c : why) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "byte " << int(static_cast<unsigned char>(c));
}

// Once no semantic below target has sweeps left, every semantic not fully inspected gets one
// more round aiming at all its faces, closest first; one already at 100 % is not visited.
TEST(ResidualSweeps, AFinalSweepVisitsEverySemanticNotFullyInspected) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));  // semantic 1 (at x = 10) on its first tour
  h.apply(sem(25, 2, kS2, 0, 1.0));              // semantic 2 (at x = -20): fully inspected on the way
  h.apply(sem(30, 1, kS1, 0, 0.99));             // above the 0.98 target: done
  h.apply(path(32));
  ASSERT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
  ASSERT_EQ(h.m.mode(), Mode::kExploration);

  h.apply(plan(33, PlanStatus::kNoGain));
  ASSERT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 1);
  EXPECT_EQ(h.last_plan.effort, 1u);
  EXPECT_NE(findSemantic(h.m.status(), 1)->last_reason.find("final sweep: 99.0 % inspected"), std::string::npos);
  // Above target, the round still asks for a tour (it aims at 100 %), and flies it.
  h.apply(plan(34, PlanStatus::kFound, 8.0));
  ASSERT_EQ(h.m.mode(), Mode::kInspection);
  h.apply(sem(40, 1, kS1, 0, 0.995));
  h.apply(path(42));  // +0.5 %: below the pass gain, the round ends
  EXPECT_EQ(h.m.mode(), Mode::kExploration);

  // Exploration has nothing either: every semantic has had its final sweep, so home.
  h.apply(plan(44, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome) << h.m.status().end_reason;
  EXPECT_EQ(findSemantic(h.m.status(), 2)->sweeps, 0u);
  EXPECT_EQ(findSemantic(h.m.status(), 1)->sweeps, 1u);
  EXPECT_EQ(h.m.status().end_reason.find("below target"), std::string::npos) << h.m.status().end_reason;
  // A restarted supervisor remembers which semantics have had it.
  sv::MissionStateMachine restored(testParams());
  restored.restore(45, h.m.checkpoint());
  for (const auto& s : restored.checkpoint().semantics) EXPECT_EQ(s.final_swept, s.status.id == 1) << s.status.id;
}

TEST(ResidualSweeps, NeedTimeToSpareAndCanBeDisabled) {
  for (const bool disabled : {false, true}) {
    sv::Params p = testParams();
    p.max_residual_sweeps = disabled ? 0 : 2;
    p.min_sweep_time_s = 2000.0;  // more than the mission has: disabled, time is not the reason
    p.final_sweep = !disabled;
    Harness h(p);
    h.applyAll(script(Start::kInspectionFlying));
    h.apply(sem(30, 1, kS1, 0, 0.11));  // +1 %: the passes end
    h.apply(path(32));
    ASSERT_EQ(h.m.mode(), Mode::kExploration);
    h.apply(plan(33, PlanStatus::kNoGain));
    EXPECT_EQ(h.m.mode(), Mode::kReturnHome) << (disabled ? "disabled" : "no time to spare");
    EXPECT_NE(h.m.status().end_reason.find("semantic 1 at 11.0 % after 0 residual sweeps, no face judged unreachable"),
              std::string::npos)
        << h.m.status().end_reason;
    // Only a lack of time is named as one (with sweeps disabled, none would have come anyway).
    const bool names_time = h.m.status().end_reason.find("no time for another sweep") != std::string::npos;
    EXPECT_EQ(names_time, !disabled) << h.m.status().end_reason;
  }
}

// A semantic whose T_hc ran out with holes left may be missing surface its inspected share (of
// the mesh) cannot show: once nothing else is left, it gets another hole coverage round first,
// then the inspection the grown mesh asks for; one round only, and none when disabled.
TEST(ResidualSweeps, HolesLeftWhenTHcRanOutGetAnotherRoundFirst) {
  enum class Then { kDisabled, kMeshCloses, kTimesOutAgain };
  for (const Then then : {Then::kDisabled, Then::kMeshCloses, Then::kTimesOutAgain}) {
    SCOPED_TRACE(static_cast<int>(then));
    sv::Params p = testParams();
    p.max_residual_hole_passes = then == Then::kDisabled ? 0 : 1;
    Harness h(p);
    h.applyAll(script(Start::kHolePlanning));  // semantic 1, 2 holes, hole coverage from 21 s
    h.apply(plan(22, PlanStatus::kFound, 20.0));
    h.apply(tick(51.5));
    h.apply(path(52));  // T_hc (30 s) spent, both holes still there: inspection
    ASSERT_EQ(h.m.mode(), Mode::kInspection);
    h.apply(plan(53, PlanStatus::kFound, 10.0));
    h.apply(sem(60, 1, kS1, 2, 0.99));  // the mesh as it is: above target
    h.apply(path(65));
    ASSERT_EQ(findSemantic(h.m.status(), 1)->phase, SemanticPhase::kInspected);
    ASSERT_EQ(h.m.mode(), Mode::kExploration);

    h.apply(plan(66, PlanStatus::kNoGain));  // exploration has nothing left
    if (then == Then::kDisabled) {
      EXPECT_EQ(h.m.mode(), Mode::kInspection);  // straight to the final sweep
      EXPECT_EQ(h.last_plan.behaviour, Behaviour::kInspection);
      continue;
    }
    ASSERT_EQ(h.m.mode(), Mode::kHoleCoverage);
    EXPECT_EQ(h.m.status().active_semantic, 1);
    EXPECT_EQ(h.last_plan.behaviour, Behaviour::kHoleCoverage);
    EXPECT_NEAR(h.m.status().behaviour_time_left_s, 30.0, 1e-9);  // a fresh T_hc
    const auto s = findSemantic(h.m.status(), 1);
    EXPECT_NE(s->last_reason.find("hole coverage again (1 of 1): 2 holes left when T_hc ran out"), std::string::npos)
        << s->last_reason;
    sv::MissionStateMachine restored(p);  // a restarted supervisor knows the round was had
    restored.restore(66, h.m.checkpoint());
    EXPECT_EQ(restored.checkpoint().semantics.at(0).residual_hole_passes, 1u);

    if (then == Then::kMeshCloses) {
      // The round's views see into the holes: the mesh closes and grows, its share drops.
      h.apply(plan(67, PlanStatus::kFound, 5.0));
      h.apply(sem(70, 1, kS1, 0, 0.9, 120));
      h.apply(path(73));
      EXPECT_EQ(h.m.mode(), Mode::kInspection);  // the new faces are inspected next
      EXPECT_EQ(h.m.status().active_semantic, 1);
      EXPECT_EQ(h.last_plan.behaviour, Behaviour::kInspection);
      continue;
    }
    // T_hc runs out again with the holes left: no second round, the final sweep comes instead.
    h.apply(plan(67, PlanStatus::kFound, 40.0));
    h.apply(tick(96.5));
    h.apply(path(97));
    ASSERT_EQ(h.m.mode(), Mode::kExploration);
    h.apply(plan(98, PlanStatus::kNoGain));
    EXPECT_EQ(h.m.mode(), Mode::kInspection);
    EXPECT_EQ(h.last_plan.behaviour, Behaviour::kInspection);
    EXPECT_NE(findSemantic(h.m.status(), 1)->last_reason.find("final sweep"), std::string::npos);
  }
}

TEST(ResidualSweeps, ASweepSurvivesASupervisorRestart) {
  sv::Params p = testParams();
  Harness h(p);
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(sem(30, 1, kS1, 0, 0.11));
  h.apply(path(32));
  h.apply(plan(33, PlanStatus::kNoGain));  // sweep 1 requested
  ASSERT_EQ(h.last_plan.effort, 1u);
  sv::MissionStateMachine restored(p);
  restored.restore(40, h.m.checkpoint());
  const auto s = findSemantic(restored.status(), 1);
  EXPECT_EQ(s->sweeps, 1u);
  std::vector<sv::Action> actions;
  for (auto service : {Service::kPlanner, Service::kMapping, Service::kVehicle})
    for (const auto& a : restored.onHeartbeat(41, service, Liveness::kAlive).actions) actions.push_back(a);
  for (const auto& a : restored.tick(42).actions) actions.push_back(a);
  ASSERT_FALSE(actions.empty());
  EXPECT_EQ(actions.back().kind, Kind::kRequestPlan);
  EXPECT_EQ(actions.back().plan.behaviour, Behaviour::kInspection);
  EXPECT_EQ(actions.back().plan.effort, 1u);
}

// Mapping has seen a semantic that meshing (maybe off-board, behind a slow link) has not meshed
// yet when exploration runs out: the robot hovers for its mesh instead of flying home without it.
TEST(MeshWait, ExplorationDoneWaitsForTheMeshOfASemanticMappingHasSeen) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));
  h.apply(seen(1, {{3, 60}, {0, 500}}));
  h.apply(seen(1.5, {{3, 90}}));
  const std::uint64_t requests = h.m.status().counters.plan_requests;
  h.apply(plan(2, PlanStatus::kNoGain));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(describe(kinds(h.last)), describe({Kind::kHold}));
  EXPECT_NE(h.m.status().last_event.find("waiting up to 30 s for the meshes of semantics 3 (150 points)"),
            std::string::npos)
      << h.m.status().last_event;
  h.apply(tick(10));
  h.apply(tick(31));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  EXPECT_EQ(h.m.status().counters.plan_requests, requests) << "hovers: no more exploration plans";
  h.apply(sem(31.5, 3, kS1, 0, 0.1));
  EXPECT_EQ(h.m.mode(), Mode::kInspection);
  EXPECT_EQ(h.m.status().active_semantic, 3);
  EXPECT_EQ(h.m.timeline().back().reason, "exploration: no gain left");
}

TEST(MeshWait, EndsAfterMeshWaitNamingTheSemantic) {
  Harness h;
  h.applyAll(script(Start::kExplorePlanning));
  h.apply(seen(1, {{3, 150}, {4, 20}}));
  h.apply(plan(2, PlanStatus::kNoGain));
  h.apply(tick(31.9));
  EXPECT_EQ(h.m.mode(), Mode::kExploration);
  h.apply(tick(32));
  EXPECT_EQ(h.m.mode(), Mode::kReturnHome);
  const std::string reason = h.m.status().end_reason;
  EXPECT_NE(reason.find("nothing left to explore or inspect (exploration: no gain left)"), std::string::npos) << reason;
  EXPECT_NE(reason.find("no mesh within mesh_wait_s 30 s of semantics 3 (150 points) seen by mapping"),
            std::string::npos)
      << reason;
  EXPECT_EQ(reason.find("4 ("), std::string::npos) << "20 points are below min_sighted_points: " << reason;
}

TEST(MeshWait, NotForFewPointsAMeshedSemanticOrWhenDisabled) {
  enum class Case { kFewPoints, kMeshed, kDisabled };
  for (const Case c : {Case::kFewPoints, Case::kMeshed, Case::kDisabled}) {
    sv::Params p = testParams();
    if (c == Case::kDisabled) p.mesh_wait_s = 0;
    Harness h(p);
    h.applyAll(script(Start::kExplorePlanning));
    // A mesh too small for the semantic behaviours: meshed, so not waited for.
    if (c == Case::kMeshed) h.apply(sem(0.5, 3, kS1, 0, 0.1, 5));
    h.apply(seen(1, {{3, c == Case::kFewPoints ? 99u : 5000u}}));
    h.apply(plan(2, PlanStatus::kNoGain));
    EXPECT_EQ(h.m.mode(), Mode::kReturnHome) << static_cast<int>(c);
  }
}

TEST(Timeline, RecordsEveryModeChangeWithReasons) {
  Harness h;
  h.applyAll(script(Start::kInspectionFlying));
  h.apply(path(32));
  const auto& tl = h.m.timeline();
  ASSERT_EQ(tl.size(), 3u);
  EXPECT_EQ(tl[0].mode, Mode::kExploration);
  EXPECT_DOUBLE_EQ(tl[0].time_s, 0.0);
  EXPECT_EQ(tl[1].mode, Mode::kInspection);
  EXPECT_EQ(tl[1].semantic, 1);
  EXPECT_DOUBLE_EQ(tl[1].time_s, 21.0);
  EXPECT_NE(tl[1].reason.find("T_e"), std::string::npos);
  EXPECT_EQ(tl[2].mode, Mode::kExploration);
  EXPECT_NE(tl[2].reason.find("tour flown"), std::string::npos);
}

TEST(Timeline, IsBounded) {
  sv::Params p = testParams();
  p.max_timeline_entries = 4;
  Harness h(p);
  h.applyAll(script(Start::kExploreFlying));
  double t = 2;
  for (int i = 0; i < 10; ++i) {
    h.apply(cmd(t += 1, Command::kPause));
    h.apply(cmd(t += 1, Command::kResume));
  }
  EXPECT_EQ(h.m.timeline().size(), 4u);
  EXPECT_EQ(h.m.status().counters.dropped_timeline_entries, 17u);  // 1 + 20 changes, 4 kept
}

// --------------------------------------------------------------------------------------------
// A fake world: a planner that answers after a compute delay, a vehicle that flies at constant
// speed and a mesher that reveals semantics as exploration proceeds and fills holes / inspected
// shares as hole-coverage and inspection paths are flown. Optional faults make it hostile.

struct FakeSemantic {
  sv::SemanticId id;
  sv::Vec3 centroid;
  std::uint32_t holes;
  int revealed_after_explorations;  // exploration segments flown before it is seen
  double share = 0.0;
  std::uint32_t faces = 80;
  bool visible = false;
};

struct Faults {
  double planner_error = 0.0;     // probability of a failure status
  double planner_silence = 0.0;   // probability of never answering
  double vehicle_reject = 0.0;    // probability of rejecting a path
  double heartbeat_drop = 0.0;    // probability per second of a heartbeat drop
  double drop_duration_max_s = 0.0;
};

struct WorldResult {
  Mode final_mode = Mode::kIdle;
  double end_time_s = 0.0;
  sv::MissionStatus status;
  std::vector<sv::ModeChange> timeline;
  std::vector<std::pair<Behaviour, sv::SemanticId>> requests;
  int outstanding_violations = 0;
  sv::Vec3 robot;
};

class FakeWorld {
 public:
  FakeWorld(sv::Params params, std::vector<FakeSemantic> semantics, int explorations, Faults faults,
            unsigned seed)
      : params_(params), m_(params), semantics_(std::move(semantics)), explorations_left_(explorations),
        faults_(faults), rng_(seed) {}

  static double dist(const sv::Vec3& a, const sv::Vec3& b) {
    return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
  }

  WorldResult run(double max_time_s) {
    const double dt = 0.1;
    for (Service s : {Service::kPlanner, Service::kMapping, Service::kVehicle}) handle(m_.onHeartbeat(t_, s, Liveness::kAlive));
    handle(m_.onRobotPosition(t_, robot_));
    handle(m_.onCommand(t_, Command::kStart));
    while (t_ < max_time_s && m_.mode() != Mode::kDone && m_.mode() != Mode::kAborted) {
      t_ += dt;
      stepVehicle(dt);
      handle(m_.onRobotPosition(t_, robot_));
      if (pending_plan_ && t_ >= pending_plan_->due) answerPlan();
      if (std::fmod(t_ + 1e-9, 1.0) < dt) oncePerSecond();
      handle(m_.tick(t_));
    }
    WorldResult r;
    r.final_mode = m_.mode();
    r.end_time_s = t_;
    r.status = m_.status();
    r.timeline = m_.timeline();
    r.requests = requests_;
    r.outstanding_violations = outstanding_violations_;
    r.robot = robot_;
    return r;
  }

 private:
  struct PendingPlan {
    sv::PlanRequest request;
    double due;
    double sent;
    bool silent;
  };
  struct Flight {
    std::uint64_t id;
    sv::Vec3 target;
    Behaviour behaviour;
    sv::SemanticId semantic;
    bool reject;
  };

  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }

  void handle(const sv::StepResult& r) {
    for (const sv::Action& a : r.actions) {
      switch (a.kind) {
        case Kind::kRequestPlan: {
          // A second request while one is unanswered and not yet timed out breaks the contract.
          const std::optional<double> unanswered =
              pending_plan_ ? std::optional<double>(pending_plan_->sent) : silent_since_;
          if (unanswered && t_ - *unanswered < params_.planner_timeout_s - 1e-9) ++outstanding_violations_;
          silent_since_.reset();
          requests_.emplace_back(a.plan.behaviour, a.plan.semantic);
          pending_plan_ = PendingPlan{a.plan, t_ + 0.5, t_, chance(faults_.planner_silence)};
          break;
        }
        case Kind::kSendPath: {
          auto it = planned_.find(a.path_id);
          ASSERT_NE(it, planned_.end()) << "path of an unknown plan";
          flight_ = it->second;
          flight_->reject = chance(faults_.vehicle_reject);
          break;
        }
        case Kind::kRetraceHome: flight_ = Flight{a.path_id, home_, Behaviour::kReturnHome, 0, chance(faults_.vehicle_reject)}; break;
        case Kind::kHold: flight_.reset(); break;
        case Kind::kMissionDone:
        case Kind::kMissionAborted: flight_.reset(); break;
      }
    }
  }

  sv::Vec3 frontier(int k) const {
    const double a = 0.9 * k;
    return {15.0 * std::cos(a), 10.0 * std::sin(a), 2.0};
  }

  FakeSemantic* semantic(sv::SemanticId id) {
    for (auto& s : semantics_) {
      if (s.id == id) return &s;
    }
    return nullptr;
  }

  void answerPlan() {
    PendingPlan p = *pending_plan_;
    pending_plan_.reset();
    if (p.silent || !planner_up_) {
      silent_since_ = p.sent;  // never answered: the supervisor must wait for its timeout
      return;
    }
    sv::PlanResult r;
    r.request_id = p.request.request_id;
    r.compute_time_s = 0.5;
    if (chance(faults_.planner_error)) {
      const PlanStatus errors[] = {PlanStatus::kNoPath, PlanStatus::kTimedOut, PlanStatus::kMapNotReady,
                                   PlanStatus::kInvalid};
      r.status = errors[std::uniform_int_distribution<int>(0, 3)(rng_)];
      handle(m_.onPlanResult(t_, r));
      return;
    }
    std::optional<sv::Vec3> target;
    switch (p.request.behaviour) {
      case Behaviour::kExploration:
        if (explorations_left_ > 0) target = frontier(explorations_flown_);
        break;
      case Behaviour::kHoleCoverage: {
        FakeSemantic* s = semantic(p.request.semantic);
        if (s && s->holes > 0) target = sv::Vec3{s->centroid.x + 3, s->centroid.y, s->centroid.z};
        break;
      }
      case Behaviour::kInspection: {
        FakeSemantic* s = semantic(p.request.semantic);
        if (s && s->share < 0.98) target = sv::Vec3{s->centroid.x - 3, s->centroid.y, s->centroid.z};
        break;
      }
      case Behaviour::kReturnHome: target = home_; break;
    }
    if (!target) {
      r.status = PlanStatus::kNoGain;
    } else {
      r.status = PlanStatus::kFound;
      r.path_cost_s = dist(robot_, *target) / kSpeed + 1.0;
      planned_[r.request_id] = Flight{r.request_id, *target, p.request.behaviour, p.request.semantic, false};
    }
    handle(m_.onPlanResult(t_, r));
  }

  void stepVehicle(double dt) {
    if (!flight_) return;
    if (flight_->reject) {
      const std::uint64_t id = flight_->id;
      flight_.reset();
      handle(m_.onPathProgress(t_, id, PathProgress::kRejected));
      return;
    }
    const double d = dist(robot_, flight_->target);
    const double step = kSpeed * dt;
    if (d > step) {
      robot_.x += (flight_->target.x - robot_.x) * step / d;
      robot_.y += (flight_->target.y - robot_.y) * step / d;
      robot_.z += (flight_->target.z - robot_.z) * step / d;
      return;
    }
    robot_ = flight_->target;
    const Flight f = *flight_;
    flight_.reset();
    onArrival(f);
    handle(m_.onPathProgress(t_, f.id, PathProgress::kArrived));
  }

  void onArrival(const Flight& f) {
    switch (f.behaviour) {
      case Behaviour::kExploration:
        ++explorations_flown_;
        --explorations_left_;
        for (auto& s : semantics_) {
          if (!s.visible && explorations_flown_ >= s.revealed_after_explorations) {
            s.visible = true;
            s.share = 0.2;
          }
        }
        break;
      case Behaviour::kHoleCoverage:
        if (FakeSemantic* s = semantic(f.semantic); s && s->holes > 0) {
          --s->holes;
          s->faces += 10;
        }
        break;
      case Behaviour::kInspection:
        if (FakeSemantic* s = semantic(f.semantic)) s->share = 0.99;
        break;
      case Behaviour::kReturnHome: break;
    }
    publishSemantics();
  }

  void publishSemantics() {
    for (const auto& s : semantics_) {
      if (s.visible) handle(m_.onSemanticUpdate(t_, {s.id, s.centroid, s.holes, s.share, s.faces}));
    }
  }

  void oncePerSecond() {
    publishSemantics();
    handle(m_.onTimeToHomeEstimate(t_, dist(robot_, home_) * 1.3 / kSpeed));
    // Heartbeat faults: one service at a time drops for a random duration.
    if (drop_until_ && t_ >= *drop_until_) {
      if (dropped_ == Service::kPlanner) planner_up_ = true;
      handle(m_.onHeartbeat(t_, dropped_, Liveness::kAlive));
      drop_until_.reset();
    } else if (!drop_until_ && chance(faults_.heartbeat_drop)) {
      dropped_ = static_cast<Service>(std::uniform_int_distribution<int>(0, 2)(rng_));
      drop_until_ = t_ + std::uniform_real_distribution<double>(0.5, faults_.drop_duration_max_s)(rng_);
      if (dropped_ == Service::kPlanner) planner_up_ = false;
      handle(m_.onHeartbeat(t_, dropped_, Liveness::kLost));
    }
  }

  static constexpr double kSpeed = 2.0;  // [m/s]
  sv::Params params_;
  sv::MissionStateMachine m_;
  std::vector<FakeSemantic> semantics_;
  int explorations_left_;
  int explorations_flown_ = 0;
  Faults faults_;
  std::mt19937 rng_;
  double t_ = 0.0;
  sv::Vec3 home_{0, 0, 1};
  sv::Vec3 robot_{0, 0, 1};
  std::optional<PendingPlan> pending_plan_;
  std::optional<double> silent_since_;
  std::map<std::uint64_t, Flight> planned_;
  std::optional<Flight> flight_;
  std::vector<std::pair<Behaviour, sv::SemanticId>> requests_;
  int outstanding_violations_ = 0;
  bool planner_up_ = true;
  Service dropped_ = Service::kPlanner;
  std::optional<double> drop_until_;
};

std::vector<FakeSemantic> threeSemantics() {
  return {
      {1, {12, 2, 1}, 2, 1},   // near, seen early, two holes
      {2, {-14, 6, 3}, 0, 3},  // no holes: straight to inspection
      {3, {6, -9, 2}, 1, 5},   // seen late, while semantic work has already been done once
  };
}

sv::Params worldParams() {
  sv::Params p;
  p.exploration_time_s = 20.0;
  p.hole_coverage_time_s = 60.0;
  p.mission_time_budget_s = 1850.0;
  return p;
}

TEST(WholeMission, ThreeSemanticsRunToDone) {
  FakeWorld world(worldParams(), threeSemantics(), 8, Faults{}, 1);
  const WorldResult r = world.run(1850.0);
  ASSERT_EQ(r.final_mode, Mode::kDone) << r.status.detail;
  EXPECT_EQ(r.outstanding_violations, 0);
  EXPECT_LT(r.end_time_s, 1850.0);
  EXPECT_NE(r.status.end_reason.find("nothing left"), std::string::npos) << r.status.end_reason;
  EXPECT_LE(FakeWorld::dist(r.robot, {0, 0, 1}), worldParams().home_radius_m + 1e-9);
  ASSERT_EQ(r.status.semantics.size(), 3u);
  for (const auto& s : r.status.semantics) {
    EXPECT_EQ(s.phase, SemanticPhase::kInspected) << s.id << ": " << s.last_reason;
    EXPECT_GT(s.inspection_time_s, 0.0) << s.id;
  }
  EXPECT_GT(r.status.semantics[0].hole_coverage_time_s, 0.0);
  EXPECT_DOUBLE_EQ(r.status.semantics[1].hole_coverage_time_s, 0.0);  // had no holes
  EXPECT_GT(r.status.semantics[2].hole_coverage_time_s, 0.0);

  // Behaviour order: S1 holes, then inspection, later S3's holes after more exploration.
  std::vector<std::pair<Mode, sv::SemanticId>> modes;
  for (const auto& c : r.timeline) modes.emplace_back(c.mode, c.semantic);
  ASSERT_GE(modes.size(), 6u);
  EXPECT_EQ(modes.front(), std::make_pair(Mode::kExploration, sv::SemanticId{0}));
  EXPECT_EQ(modes[1], std::make_pair(Mode::kHoleCoverage, sv::SemanticId{1}));
  EXPECT_EQ(modes[2], std::make_pair(Mode::kInspection, sv::SemanticId{1}));
  EXPECT_EQ(modes[modes.size() - 2].first, Mode::kReturnHome);
  EXPECT_EQ(modes.back().first, Mode::kDone);
  auto first = [&](Mode m, sv::SemanticId id) {
    return std::find(modes.begin(), modes.end(), std::make_pair(m, id)) - modes.begin();
  };
  EXPECT_LT(first(Mode::kInspection, 1), first(Mode::kHoleCoverage, 3));
  EXPECT_LT(first(Mode::kHoleCoverage, 3), first(Mode::kInspection, 3));
  for (const auto& [behaviour, id] : r.requests) {
    if (behaviour == Behaviour::kHoleCoverage) {
      EXPECT_NE(id, 2) << "S2 has no holes";
    }
  }
}

TEST(WholeMission, TightBudgetReturnsHomeInTime) {
  sv::Params p = worldParams();
  p.mission_time_budget_s = 120.0;
  p.return_home_reserve_s = 15.0;
  FakeWorld world(p, threeSemantics(), 50, Faults{}, 2);
  const WorldResult r = world.run(400.0);
  ASSERT_EQ(r.final_mode, Mode::kDone) << r.status.detail;
  EXPECT_NE(r.status.end_reason.find("time budget"), std::string::npos) << r.status.end_reason;
  EXPECT_LE(r.end_time_s, p.mission_time_budget_s);
  EXPECT_EQ(r.outstanding_violations, 0);
}

// Hostile worlds: random planner errors and silences, rejected paths, heartbeat drops (some longer
// than the hold timeout). The mission must always end, within budget, never with two requests out.
TEST(WholeMission, SurvivesRandomFaults) {
  int done = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    Faults f;
    f.planner_error = 0.15;
    f.planner_silence = 0.05;
    f.vehicle_reject = 0.08;
    f.heartbeat_drop = 0.01;
    f.drop_duration_max_s = 14.0;
    FakeWorld world(worldParams(), threeSemantics(), 8, f, seed);
    const WorldResult r = world.run(3000.0);
    EXPECT_TRUE(r.final_mode == Mode::kDone || r.final_mode == Mode::kAborted)
        << "seed " << seed << ": " << r.status.detail;
    EXPECT_LE(r.end_time_s, worldParams().mission_time_budget_s) << "seed " << seed;
    EXPECT_EQ(r.outstanding_violations, 0) << "seed " << seed;
    EXPECT_EQ(r.status.counters.rejected_inputs, r.status.counters.stale_results) << "seed " << seed;
    done += r.final_mode == Mode::kDone;
  }
  EXPECT_GE(done, 30);  // aborts need three rejected fallbacks in a row: rare
}

}  // namespace
