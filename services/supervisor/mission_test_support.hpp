// Shared by the supervisor's state-machine tests: small round parameters, scripted input events,
// a harness that feeds them to a MissionStateMachine, and the scripted starting states.
#pragma once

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
  enum class Type { kCommand, kSemantic, kSighting, kPosition, kPlan, kPath, kHeartbeat, kTimeToHome, kSuspended, kTick };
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
Event suspended(double at) {
  Event e;
  e.type = Event::Type::kSuspended;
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
      case Event::Type::kSuspended: last = m.onVehicleSuspended(e.at, "a pilot took over"); break;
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

}  // namespace
