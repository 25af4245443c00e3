#include "supervisor/mission_state_machine.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "supervisor/text.hpp"

namespace swap::supervisor {
namespace {
constexpr std::size_t kMaxPlanReason = 240;  // characters of a planner's reason kept in events and reasons
}  // namespace

MissionStateMachine::MissionStateMachine(Params params)
    : params_((params.validate(), params)), exchange_(params), budget_(params), scheduler_(params) {}

void MissionStateMachine::restore(double now_s, const MissionCheckpoint& c) {
  if (started()) throw std::invalid_argument("mission checkpoint: the mission has already started here");
  c.mission.validate(c.taken_at_s, now_s);
  state_ = c.mission;
  // What was in flight died with the old instance; the services prove themselves again.
  exchange_.clear(now_s);
  watch_.loseAll(now_s);
  last_now_s_ = now_s;
  have_time_ = true;
  last_event_ = "supervisor restarted";
  recordMode(now_s, "supervisor restarted: resuming " + std::string(toString(state_.behaviour)));
}

Mode MissionStateMachine::mode() const {
  if (state_.behaviour == Mode::kIdle || isTerminal(state_.behaviour)) return state_.behaviour;
  if (state_.paused) return Mode::kPaused;
  // Return home keeps going without the planner or the map: it can retrace known free space.
  if (state_.behaviour != Mode::kReturnHome && watch_.anyLost()) return Mode::kHold;
  return state_.behaviour;
}

bool MissionStateMachine::matchesCurrent(Behaviour behaviour, SemanticId semantic) const {
  const Mode m = mode();
  if (m == Mode::kPaused || m == Mode::kHold || exchange_.path()) return false;
  const auto current = behaviourOf(state_.behaviour);
  if (!current || *current != behaviour) return false;
  return !isSemanticBehaviour(state_.behaviour) || semantic == state_.active_semantic;
}

MissionStatus MissionStateMachine::status() const {
  return describe(state_, mode(), watch_, exchange_, budget_, last_now_s_, last_event_);
}

bool MissionStateMachine::begin(double now_s, StepResult& out) {
  if (!std::isfinite(now_s) || (have_time_ && now_s < last_now_s_)) {
    ++state_.counters.rejected_inputs;
    out.accepted = false;
    out.rejection = !std::isfinite(now_s) ? "time is not finite" : "time went backwards";
    return false;
  }
  MissionBudget::charge(state_, mode(), have_time_ ? now_s - last_now_s_ : 0.0);
  last_now_s_ = now_s;
  have_time_ = true;
  return true;
}

StepResult MissionStateMachine::finish(double now_s, StepResult out) {
  checkTimers(now_s, out);
  drive(now_s, out);
  recordMode(now_s, last_event_);  // safety net; transitions record their own reason first
  return out;
}

template <class Handler>
StepResult MissionStateMachine::handle(double now_s, Handler&& handler) {
  StepResult out;
  if (!begin(now_s, out)) return out;
  if (std::string why = handler(out); !why.empty()) return reject(now_s, std::move(out), std::move(why));
  return finish(now_s, std::move(out));
}

StepResult MissionStateMachine::reject(double now_s, StepResult out, std::string reason) {
  ++state_.counters.rejected_inputs;
  out.accepted = false;
  out.rejection = std::move(reason);
  return finish(now_s, std::move(out));
}

void MissionStateMachine::recordMode(double now_s, const std::string& reason) {
  const Mode m = mode();
  const SemanticId semantic = isSemanticBehaviour(state_.behaviour) && !isTerminal(m) ? state_.active_semantic : 0;
  if (state_.timeline.record(now_s, m, semantic, reason, params_.max_timeline_entries))
    ++state_.counters.dropped_timeline_entries;
}

void MissionStateMachine::hold(StepResult& out, const std::string& reason) {
  if (!out.actions.empty() && out.actions.back().kind == Action::Kind::kHold) return;
  out.actions.push_back(Action::of(Action::Kind::kHold, reason));
}

void MissionStateMachine::abandonPath(StepResult& out, const std::string& reason) {
  if (exchange_.abandon()) hold(out, reason);
}

void MissionStateMachine::countFailure(double now_s, const std::string& reason) {
  last_event_ = exchange_.failure(now_s, reason, state_.counters);
}

// A path that failed: a failure of its behaviour, or of the planner-free way home, which aborts
// the mission after max_consecutive_failures; true if it did.
bool MissionStateMachine::pathFailed(double now_s, StepResult& out, const PlanExchange::Path& path,
                                     const std::string& reason, const std::string& abort_reason) {
  if (!path.retrace) {
    countFailure(now_s, reason);
    return false;
  }
  const auto n = exchange_.failFallback(now_s, params_.plan_retry_delay_s);
  last_event_ = reason;
  if (n < params_.max_consecutive_failures) return false;
  abortMission(now_s, out, abort_reason + " " + std::to_string(n) + " times");
  return true;
}

void MissionStateMachine::requestPlan(double now_s, Behaviour behaviour, SemanticId semantic, StepResult& out) {
  Budgets budgets{budget_.behaviourTimeLeft(state_, last_now_s_), budget_.missionTimeLeft(state_, last_now_s_), 0};
  if (behaviour == Behaviour::kInspection && state_.semantics.at(semantic).sweeping)
    budgets.effort = state_.semantics.at(semantic).status.sweeps;
  out.actions.push_back(Action::of(Action::Kind::kRequestPlan, ""));
  out.actions.back().plan = exchange_.request(now_s, state_.next_id++, behaviour, semantic, budgets);
  ++state_.counters.plan_requests;
}

void MissionStateMachine::setBehaviour(double now_s, Mode behaviour, SemanticId semantic, const std::string& reason) {
  state_.behaviour = behaviour;
  state_.active_semantic = semantic;
  mesh_wait_.reset();
  exchange_.restart();
  recordMode(now_s, reason);
}

void MissionStateMachine::chooseNext(double now_s, const std::string& reason) {
  // Algorithm 1 first (semantics with holes, closest first), then Algorithm 2 (closest
  // uninspected), then back to exploration with a fresh T_e.
  if (const auto id = scheduler_.closest(state_, robotOrHome(), true)) {
    scheduler_.beginHoleCoverage(state_.semantics.at(*id));
    setBehaviour(now_s, Mode::kHoleCoverage, *id, reason);
    return;
  }
  if (const auto id = scheduler_.closest(state_, robotOrHome(), false)) {
    scheduler_.beginInspection(state_.semantics.at(*id));
    setBehaviour(now_s, Mode::kInspection, *id, reason);
    return;
  }
  state_.exploration_elapsed_s = 0.0;
  setBehaviour(now_s, Mode::kExploration, 0, reason);
}

void MissionStateMachine::finishExploration(double now_s, StepResult& out, const std::string& reason) {
  if (scheduler_.hasPendingWork(state_)) {
    chooseNext(now_s, reason);
    return;
  }
  std::string unmeshed;
  if (waitForMeshes(now_s, out, reason, unmeshed)) return;
  if (const auto sweep =
          scheduler_.sweepCandidate(state_, robotOrHome(), sweepTime())) {  // (a new behaviour ends the wait)
    startSweep(now_s, *sweep, reason + unmeshed);
    return;
  }
  std::string why =
      "nothing left to explore or inspect (" + reason + ")" + scheduler_.belowTargetSummary(state_) + unmeshed;
  if (scheduler_.sweepCandidate(state_, robotOrHome(), sweepTime(), /*ignore_time=*/true))
    why += "; no time for another sweep (" + seconds(std::max(0.0, spare())) +
           " to spare before the return home, min_sweep_time_s " + seconds(params_.min_sweep_time_s) + ")";
  enterReturnHome(now_s, out, why);
}

// Semantics mapping has seen but meshing has not reported yet would be left behind: hover for
// their meshes, once, up to mesh_wait_s (stepExploration comes back here while it lasts). True
// while waiting; `unmeshed` says which meshes never came once the wait is over.
bool MissionStateMachine::waitForMeshes(double now_s, StepResult& out, const std::string& reason,
                                        std::string& unmeshed) {
  const auto awaited = scheduler_.awaitedMeshes(state_);
  if (awaited.empty() || params_.mesh_wait_s <= 0.0) return false;
  if (mesh_wait_ && now_s - mesh_wait_->since_s < params_.mesh_wait_s) return true;  // every tick while it lasts
  const std::string ids = SemanticScheduler::describeSightings(state_, awaited);
  if (mesh_wait_) {  // over: given up on, once
    for (const SemanticId id : awaited) state_.sightings.at(id).given_up = true;
    unmeshed =
        "; no mesh within mesh_wait_s " + seconds(params_.mesh_wait_s) + " of semantics " + ids + " seen by mapping";
    return false;
  }
  mesh_wait_ = MeshWait{now_s, reason};
  last_event_ = reason + "; waiting up to " + seconds(params_.mesh_wait_s) + " for the meshes of semantics " + ids +
                " seen by mapping";
  hold(out, last_event_);
  return true;
}

void MissionStateMachine::startSweep(double now_s, Sweep sweep, const std::string& reason) {
  const std::string what = scheduler_.beginSweep(state_.semantics.at(sweep.id), sweep.kind);
  setBehaviour(now_s, sweep.kind == Sweep::Kind::kHoles ? Mode::kHoleCoverage : Mode::kInspection, sweep.id,
               reason + "; semantic " + std::to_string(sweep.id) + " " + what);
}

void MissionStateMachine::finishSemanticPhase(double now_s, SemanticPhase phase, const std::string& reason) {
  scheduler_.endPhase(active(), phase, reason);
  last_event_ = "semantic " + std::to_string(state_.active_semantic) + ": " + reason;
  chooseNext(now_s, last_event_);
}

void MissionStateMachine::finishInspectionTour(double now_s) {
  const bool holes_waiting = scheduler_.closest(state_, robotOrHome(), true).has_value();
  const auto end = scheduler_.afterTour(state_, state_.active_semantic, holes_waiting, spare());
  if (end) return finishSemanticPhase(now_s, end->phase, end->reason);
  last_event_ = "semantic " + std::to_string(state_.active_semantic) + ": " + active().status.last_reason;
  // the next drive requests the next tour
}

void MissionStateMachine::enterReturnHome(double now_s, StepResult& out, const std::string& reason) {
  abandonPath(out, "return home: " + reason);
  if (isSemanticBehaviour(state_.behaviour)) active().status.last_reason = "interrupted by return home";
  state_.paused = false;
  state_.use_retrace = false;
  exchange_.resetFallback();
  state_.end_reason = reason;
  last_event_ = "return home: " + reason;
  setBehaviour(now_s, Mode::kReturnHome, 0, reason);
}

void MissionStateMachine::finishMission(double now_s, StepResult& out, const std::string& reason) {
  endMission(now_s, out, Mode::kDone, reason,
             state_.end_reason.empty() ? reason : reason + " (returned because: " + state_.end_reason + ")");
}

void MissionStateMachine::abortMission(double now_s, StepResult& out, const std::string& reason) {
  hold(out, reason);
  endMission(now_s, out, Mode::kAborted, reason, reason);
}

void MissionStateMachine::endMission(double now_s, StepResult& out, Mode end, const std::string& reason,
                                     const std::string& end_reason) {
  exchange_.abandon();
  state_.paused = false;
  state_.end_reason = end_reason;
  last_event_ = reason;
  setBehaviour(now_s, end, 0, reason);
  out.actions.push_back(
      Action::of(end == Mode::kDone ? Action::Kind::kMissionDone : Action::Kind::kMissionAborted, end_reason));
}

void MissionStateMachine::checkTimers(double now_s, StepResult& out) {
  if (!started() || isTerminal(state_.behaviour)) return;

  if (const auto request = exchange_.expired(now_s, params_.planner_timeout_s)) {
    ++state_.counters.planner_timeouts;
    if (matchesCurrent(request->behaviour, request->semantic))
      countFailure(now_s, "planner timeout: no result for request " + std::to_string(request->id) + " within " +
                              seconds(params_.planner_timeout_s));
  }

  if (const auto path = exchange_.overdue(now_s)) {
    ++state_.counters.path_timeouts;
    const std::string reason = "path " + std::to_string(path->id) + " not completed in time";
    hold(out, reason);
    if (pathFailed(now_s, out, *path, reason, "return-home fallback failed")) return;
  }

  if (!isWorking(state_.behaviour)) return;
  if (const auto lost = watch_.lostLongerThan(now_s, params_.hold_timeout_s))
    enterReturnHome(now_s, out,
                    std::string(toString(*lost)) + " heartbeat lost for more than " + seconds(params_.hold_timeout_s));
  if (isWorking(state_.behaviour))
    if (const auto why = budget_.returnHomeDue(state_, last_now_s_)) enterReturnHome(now_s, out, *why);
}

void MissionStateMachine::drive(double now_s, StepResult& out) {
  // Transitions that need no outside answer chain within one call; the bound only guards bugs.
  for (int guard = 0; guard < 64; ++guard) {
    if (!started() || isTerminal(state_.behaviour)) return;
    const Mode m = mode();
    if (m == Mode::kPaused || m == Mode::kHold) return;
    if (exchange_.path()) return;  // budgets are checked between path segments, never mid-segment
    if (state_.behaviour == Mode::kReturnHome) {
      driveReturnHome(now_s, out);
      return;
    }
    if (exchange_.outstanding()) return;  // only one plan request outstanding
    if (!stepBehaviour(now_s, out)) return;
  }
}

// Built only when a behaviour is given up (stepBehaviour runs on every step). The last failure
// says why: a robot that cannot reach the roadmap is not an unreachable face.
std::string MissionStateMachine::gaveUp() const {
  return "gave up after " + std::to_string(exchange_.failures()) + " consecutive failures" +
         (exchange_.lastFailure().empty() ? "" : " (the last: " + exchange_.lastFailure() + ")");
}

bool MissionStateMachine::stepBehaviour(double now_s, StepResult& out) {
  if (state_.behaviour == Mode::kExploration) return stepExploration(now_s, out);
  if (state_.behaviour == Mode::kHoleCoverage) return stepHoleCoverage(now_s, out);
  return state_.behaviour == Mode::kInspection && stepInspection(now_s, out);
}

bool MissionStateMachine::stepExploration(double now_s, StepResult& out) {
  if (mesh_wait_) {                                 // exploration is done: waiting for meshes, or for the wait to end
    const std::string reason = mesh_wait_->reason;  // a copy: ending the wait destroys it
    finishExploration(now_s, out, reason);
    return !mesh_wait_;
  }
  if (exchange_.failures() >= params_.max_consecutive_failures) {
    finishExploration(now_s, out, "exploration " + gaveUp());
    return true;
  }
  if (state_.exploration_elapsed_s >= params_.exploration_time_s && scheduler_.hasPendingWork(state_)) {
    chooseNext(now_s, "exploration time T_e elapsed");
    return true;
  }
  if (!exchange_.mayRequest(now_s)) return false;  // after a failure
  requestPlan(now_s, Behaviour::kExploration, 0, out);
  return false;
}

bool MissionStateMachine::stepHoleCoverage(double now_s, StepResult& out) {
  SemanticRecord& record = active();
  if (record.status.holes < params_.min_holes_for_coverage) {
    finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "no holes left");
    return true;
  }
  if (record.hole_time_this_round_s >= params_.hole_coverage_time_s) {
    record.holes_timed_out = true;  // another round may come at the end
    finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "hole coverage time T_hc spent");
    return true;
  }
  if (exchange_.failures() >= params_.max_consecutive_failures) {
    finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "hole coverage " + gaveUp());
    return true;
  }
  if (!exchange_.mayRequest(now_s)) return false;  // after a failure
  requestPlan(now_s, Behaviour::kHoleCoverage, state_.active_semantic, out);
  return false;
}

bool MissionStateMachine::stepInspection(double now_s, StepResult& out) {
  SemanticRecord& record = active();
  if (record.status.inspected_share >= scheduler_.roundTarget(record)) {
    finishSemanticPhase(now_s, SemanticPhase::kInspected, "inspected share reached");
    return true;
  }
  if (exchange_.failures() >= params_.max_consecutive_failures) {
    // Once, the semantic waits for a retry after every other one (from elsewhere the planner
    // may well reach it); the second time it is given up.
    if (record.sweeping) {
      finishSemanticPhase(now_s, SemanticPhase::kInspected, "residual sweep " + gaveUp());
    } else if (!record.deferred) {
      record.deferred = true;
      finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "inspection " + gaveUp() + ", retried last");
    } else {
      finishSemanticPhase(now_s, SemanticPhase::kInspected, "inspection " + gaveUp());
    }
    return true;
  }
  if (!exchange_.mayRequest(now_s)) return false;  // after a failure
  requestPlan(now_s, Behaviour::kInspection, state_.active_semantic, out);
  return false;
}

void MissionStateMachine::driveReturnHome(double now_s, StepResult& out) {
  if (budget_.robot() && distance(*budget_.robot(), state_.home) <= params_.home_radius_m) {
    finishMission(now_s, out, "at home");
    return;
  }
  if (!state_.use_retrace && exchange_.failures() >= params_.max_consecutive_failures) {
    state_.use_retrace = true;
    last_event_ =
        "return-home planning failed " + std::to_string(exchange_.failures()) + " times; retracing known free space";
  }
  if (state_.use_retrace || watch_.lost(Service::kPlanner)) {
    // The first fallback goes at once; only a repeated one waits out the retry delay.
    if (exchange_.fallbackFailures() > 0 && !exchange_.mayRequest(now_s)) return;
    // The fallback does not need the planner, so it does not wait for an outstanding request.
    const std::uint64_t id = state_.next_id++;
    const double to_home = budget_.timeToHome(state_, last_now_s_);
    exchange_.flying({id, Behaviour::kReturnHome, 0,
                      now_s + to_home * params_.path_timeout_factor + params_.path_timeout_margin_s, true});
    ++state_.counters.paths_sent;
    out.actions.push_back(Action::of(
        Action::Kind::kRetraceHome, state_.use_retrace ? "return-home planning failed" : "planner heartbeat lost", id));
    return;
  }
  if (exchange_.outstanding() || !exchange_.mayRequest(now_s)) return;
  requestPlan(now_s, Behaviour::kReturnHome, 0, out);
}

StepResult MissionStateMachine::tick(double now_s) {
  return handle(now_s, [](StepResult&) { return std::string(); });
}

// Why a command cannot be carried out now ("" when it can).
std::string MissionStateMachine::commandRefusal(Command command) const {
  const std::string name(toString(command));
  if (command == Command::kStart) {
    if (state_.behaviour != Mode::kIdle) return "start: mission already started";
    for (std::size_t i = 0; i < kServiceCount; ++i)
      if (watch_.lost(static_cast<Service>(i)))
        return "start: " + std::string(toString(static_cast<Service>(i))) + " heartbeat not alive";
    return budget_.robot() ? "" : "start: no robot position yet (home unknown)";
  }
  if (command > Command::kReturnHome) return "unknown command";
  if (!started()) return name + ": mission not started";
  if (isTerminal(state_.behaviour)) return name + ": mission is " + std::string(toString(state_.behaviour));
  if (command == Command::kPause && state_.paused) return "pause: already paused";
  if (command == Command::kResume && !state_.paused) return "resume: not paused";
  if (command == Command::kReturnHome && state_.behaviour == Mode::kReturnHome)
    return "return_home: already returning home";
  return "";
}

StepResult MissionStateMachine::onCommand(double now_s, Command command) {
  return handle(now_s, [&](StepResult& out) {
    if (auto why = commandRefusal(command); !why.empty()) return why;
    switch (command) {
      case Command::kStart:
        state_.start_time_s = now_s;
        state_.home = *budget_.robot();
        state_.exploration_elapsed_s = 0.0;
        last_event_ = "start command";
        setBehaviour(now_s, Mode::kExploration, 0, "start command");
        break;
      case Command::kPause:
        state_.paused = true;
        abandonPath(out, "paused");
        hold(out, "paused");
        last_event_ = "pause command";
        recordMode(now_s, "pause command");
        break;
      case Command::kResume:
        state_.paused = false;
        last_event_ = "resume command";
        recordMode(now_s, watch_.anyLost() && state_.behaviour != Mode::kReturnHome
                              ? "resume command, but a heartbeat is still lost"
                              : "resume command");
        break;
      default:
        if (command == Command::kAbort)
          abortMission(now_s, out, "abort command");
        else
          enterReturnHome(now_s, out, "return_home command");
    }
    return std::string();
  });
}

StepResult MissionStateMachine::onVehicleSuspended(double now_s, const std::string& why) {
  return handle(now_s, [&](StepResult& out) {
    if (!started() || isTerminal(state_.behaviour) || state_.paused) return std::string();
    state_.paused = true;
    abandonPath(out, "vehicle suspended");
    hold(out, "vehicle suspended");
    last_event_ = "vehicle suspended: " + why;
    recordMode(now_s, last_event_ + "; an operator's resume continues");
    return std::string();
  });
}

StepResult MissionStateMachine::onSemanticUpdate(double now_s, const SemanticUpdate& update) {
  return handle(now_s, [&](StepResult&) {
    if (update.id == 0) return std::string("semantic update: id 0 is reserved for 'none'");
    if (!finite(update.centroid)) return std::string("semantic update: centroid is not finite");
    if (!std::isfinite(update.inspected_share) || update.inspected_share < 0.0 || update.inspected_share > 1.0)
      return std::string("semantic update: inspected share outside [0, 1]");
    auto [it, inserted] = state_.semantics.try_emplace(update.id);
    SemanticStatus& s = it->second.status;
    if (inserted) {
      s.id = update.id;
      s.phase = SemanticPhase::kDetected;
      s.last_reason = "detected";
      state_.sightings.erase(update.id);  // meshed now: no longer a sighting
      last_event_ = "semantic " + std::to_string(update.id) + " detected";
    }
    s.centroid = update.centroid;
    s.holes = update.holes;
    s.faces = update.faces;
    s.inspected_share = update.inspected_share;
    if (const auto reopened = scheduler_.reopenIfGrown(it->second))
      last_event_ = "semantic " + std::to_string(update.id) + " " + *reopened;
    scheduler_.settle(it->second);
    return std::string();
  });
}

StepResult MissionStateMachine::onSemanticSighting(double now_s, const std::map<SemanticId, std::uint32_t>& points) {
  return handle(now_s, [&](StepResult&) {
    for (const auto& [id, n] : points)
      if (id != 0 && !state_.semantics.count(id)) state_.sightings[id].points += n;
    return std::string();
  });
}

StepResult MissionStateMachine::onRobotPosition(double now_s, const Vec3& position) {
  return handle(now_s, [&](StepResult&) {
    if (!finite(position)) return std::string("robot position is not finite");
    budget_.robotAt(position);
    return std::string();
  });
}

StepResult MissionStateMachine::onTimeToHomeEstimate(double now_s, double time_to_home_s) {
  return handle(now_s, [&](StepResult&) {
    if (!std::isfinite(time_to_home_s) || time_to_home_s < 0.0)
      return std::string("time-to-home estimate must be finite and >= 0");
    budget_.plannerTimeToHome(time_to_home_s, now_s);
    return std::string();
  });
}

StepResult MissionStateMachine::onHeartbeat(double now_s, Service service, Liveness liveness) {
  return handle(now_s, [&](StepResult& out) {
    if (static_cast<std::size_t>(service) >= kServiceCount) return std::string("heartbeat: unknown service");
    if (liveness != Liveness::kAlive && liveness != Liveness::kLost) return std::string("heartbeat: unknown liveness");
    const bool was_flying = started() && isWorking(mode());
    if (!watch_.apply({service, liveness}, now_s)) return std::string();
    const std::string what =
        std::string(toString(service)) + (liveness == Liveness::kAlive ? " heartbeat back" : " heartbeat lost");
    if (started()) last_event_ = what;
    if (liveness == Liveness::kLost && was_flying) {
      abandonPath(out, what);
      hold(out, what);
    }
    recordMode(now_s, what);
    return std::string();
  });
}

StepResult MissionStateMachine::refreshServices(double now_s, const std::vector<ServiceWatch::Change>& changes) {
  StepResult all;
  for (const auto& change : changes) {
    auto r = onHeartbeat(now_s, change.service, change.liveness);
    for (auto& a : r.actions) all.actions.push_back(std::move(a));
  }
  return all;
}

void MissionStateMachine::onNoGain(double now_s, Behaviour behaviour, StepResult& out) {
  if (behaviour == Behaviour::kExploration) return finishExploration(now_s, out, "exploration: no gain left");
  if (behaviour == Behaviour::kReturnHome) return finishMission(now_s, out, "planner reports already home");
  if (behaviour == Behaviour::kHoleCoverage)
    return finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "no admissible hole viewpoint (no_gain)");
  finishSemanticPhase(now_s, SemanticPhase::kInspected, "nothing left to inspect (no_gain)");
}

StepResult MissionStateMachine::onPlanResult(double now_s, const PlanResult& result) {
  return handle(now_s, [&](StepResult& out) {
    if (static_cast<std::uint8_t>(result.status) > static_cast<std::uint8_t>(PlanStatus::kInvalid))
      return std::string("plan result: unknown status");
    const auto request = exchange_.answer(result.request_id);
    if (!request) {
      ++state_.counters.stale_results;
      return "plan result: request " + std::to_string(result.request_id) + " is not outstanding";
    }
    if (std::isfinite(result.compute_time_s) && result.compute_time_s >= 0.0)
      state_.counters.planner_compute_time_s += result.compute_time_s;
    if (!matchesCurrent(request->behaviour, request->semantic)) {
      // Superseded (pause, hold, behaviour change): its path would start from a stale state.
      ++state_.counters.discarded_results;
      last_event_ = "discarded result of request " + std::to_string(request->id) + " (behaviour no longer active)";
      return std::string();
    }
    std::string what = std::string(toString(request->behaviour)) + " plan " + std::string(toString(result.status));
    if (result.status != PlanStatus::kFound && !result.reason.empty())
      what += ": " + boundedText(result.reason, kMaxPlanReason);
    if (request->behaviour == Behaviour::kInspection &&
        (result.status == PlanStatus::kFound || result.status == PlanStatus::kNoGain))
      state_.semantics.at(request->semantic).status.unreachable_faces = result.residual_faces;
    const auto verdict = exchange_.judge(now_s, *request, result, what, state_.counters);
    using Kind = PlanExchange::Verdict::Kind;
    if (verdict.kind == Kind::kFly)
      out.actions.push_back(Action::of(Action::Kind::kSendPath, what, request->id));
    else if (verdict.kind == Kind::kNoGain)
      onNoGain(now_s, request->behaviour, out);
    else if (verdict.kind == Kind::kUnreachable)
      finishSemanticPhase(now_s, SemanticPhase::kHolesDone, "no reachable hole viewpoint (" + what + ")");
    else
      last_event_ = verdict.event;  // a failure, or a retry
    return std::string();
  });
}

StepResult MissionStateMachine::onPathProgress(double now_s, std::uint64_t path_id, PathProgress progress) {
  return handle(now_s, [&](StepResult& out) {
    if (progress != PathProgress::kArrived && progress != PathProgress::kRejected)
      return std::string("path progress: unknown value");
    const auto path = exchange_.ended(path_id);
    if (!path) {
      ++state_.counters.stale_results;
      return "path progress: path " + std::to_string(path_id) + " is not active";
    }
    if (progress == PathProgress::kRejected) {
      ++state_.counters.paths_rejected;
      pathFailed(now_s, out, *path, "vehicle rejected path " + std::to_string(path_id),
                 "vehicle rejected the return-home fallback");
    } else if (++state_.counters.paths_arrived; path->behaviour == Behaviour::kReturnHome) {
      finishMission(now_s, out, "arrived home");
    } else {
      exchange_.succeeded();
      if (path->behaviour == Behaviour::kInspection) finishInspectionTour(now_s);
    }
    return std::string();
  });
}

}  // namespace swap::supervisor
