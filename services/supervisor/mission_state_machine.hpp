// The mission supervisor's behaviour switching (SWAP paper, section III, Algorithms 1 and 2) and
// failsafes, as a pure state machine: every call takes the current time `now_s`, mutates the
// state and returns the actions the DDS node must carry out. No clocks, threads or I/O inside.
//
// Behaviours: exploration for T_e, then hole coverage semantic by semantic (closest first, T_hc
// each), then inspection semantic by semantic (closest uninspected first; another tour while the
// last one raised the inspected share by min_inspection_pass_gain, up to max_inspection_passes;
// a semantic whose planning fails max_consecutive_failures times is retried once after all the
// others), then exploration again. A semantic with holes detected during inspection is served
// after the current tour (Algorithm 2's loop condition). Where the time left would not cover
// another tour and the first tours of the semantics still waiting, the further tours wait until
// those are flown. When exploration has nothing left while mapping has seen semantics that
// meshing has not reported yet, the robot hovers up to mesh_wait_s for their meshes. When
// exploration has nothing left and every semantic has had its tours, the time left goes to hole
// rounds again, residual sweeps and a final sweep (semantic_scheduler.hpp), then home. Budgets
// are checked between path segments, never mid-segment; the return-home trigger and the
// failsafes act immediately. See FAILSAFES.md.
//
// The machine holds its durable state in one MissionState (checkpoint() is a copy) and works
// with its collaborators: ServiceWatch (who is alive), PlanExchange (the request and the path in
// flight, failures), MissionBudget (time), SemanticScheduler (which semantic next).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "supervisor/mission_budget.hpp"
#include "supervisor/mission_state.hpp"
#include "supervisor/mission_types.hpp"
#include "supervisor/plan_exchange.hpp"
#include "supervisor/semantic_scheduler.hpp"
#include "supervisor/service_watch.hpp"

namespace swap::supervisor {

/// The mission's status from its parts, at `now_s` (MissionStateMachine::status()).
MissionStatus describe(const MissionState& mission, Mode mode, const ServiceWatch& services,
                       const PlanExchange& exchange, const MissionBudget& budget, double now_s,
                       const std::string& last_event);

/// The mission supervisor's state machine. Not thread-safe; one caller drives it.
class MissionStateMachine {
 public:
  /// Throws core::ParamError (a std::invalid_argument) if the params are invalid.
  explicit MissionStateMachine(Params params = {});

  /// A command from the ground; rejected with a reason when it makes no sense in this state.
  StepResult onCommand(double now_s, Command command);
  /// A semantic mesh summary (new or updated).
  StepResult onSemanticUpdate(double now_s, const SemanticUpdate& update);
  /// Mapping's semantic points of one scan, counted by semantic id (0 is none, ignored): semantics
  /// that exist before their first mesh.
  StepResult onSemanticSighting(double now_s, const std::map<SemanticId, std::uint32_t>& points);
  /// The robot's current position; the position at start becomes home.
  StepResult onRobotPosition(double now_s, const Vec3& position);
  /// The planner's answer; results not matching the outstanding request are rejected as stale.
  StepResult onPlanResult(double now_s, const PlanResult& result);
  /// The vehicle's report on a path it was sent.
  StepResult onPathProgress(double now_s, std::uint64_t path_id, PathProgress progress);
  /// The vehicle left swap's control (a pilot took over, an autopilot failsafe): the mission
  /// pauses, for an operator's resume.
  StepResult onVehicleSuspended(double now_s, const std::string& why);
  /// Why `command` would be rejected now ("" when it would be taken).
  std::string refusal(Command command) const { return commandRefusal(command); }
  /// Heartbeat liveness change of a service.
  StepResult onHeartbeat(double now_s, Service service, Liveness liveness);
  /// The planner side's time-to-home estimate [s] (along its graph).
  StepResult onTimeToHomeEstimate(double now_s, double time_to_home_s);
  /// Time passes: timeouts, retries and the return-home trigger. Call it regularly (e.g. 10 Hz).
  StepResult tick(double now_s);

  /// The services' heartbeats as they arrive (wall time), and their liveness changes as the
  /// table finds them (refreshServices applies each like onHeartbeat, in mission time).
  ServiceWatch& services() { return watch_; }
  StepResult refreshServices(double now_s, const std::vector<ServiceWatch::Change>& changes);

  /// The mission so far, for persistence; only meaningful once started.
  MissionCheckpoint checkpoint() const { return {last_now_s_, state_}; }
  /// Takes up a mission of a previous instance at `now_s` (same clock): it resumes in hold, every
  /// service counted lost until its heartbeat is seen (the hold timeout runs from now). Only on a
  /// machine that has not started. Throws std::invalid_argument naming the first inconsistent
  /// field (the machine is then unchanged).
  void restore(double now_s, const MissionCheckpoint& checkpoint);

  /// The current (effective) mode.
  Mode mode() const;
  /// A snapshot of the status at the last call's time.
  MissionStatus status() const;
  /// Mode changes, oldest first (at most params.max_timeline_entries).
  const std::vector<ModeChange>& timeline() const { return state_.timeline.entries(); }
  const Params& params() const { return params_; }

 private:
  bool begin(double now_s, StepResult& out);
  StepResult finish(double now_s, StepResult out);
  StepResult reject(double now_s, StepResult out, std::string reason);
  /// An event: `handler(out)` returns why the input is rejected ("" when taken); the time-driven
  /// checks and the driver run either way.
  template <class Handler>
  StepResult handle(double now_s, Handler&& handler);
  std::string commandRefusal(Command command) const;

  void checkTimers(double now_s, StepResult& out);
  void drive(double now_s, StepResult& out);
  bool stepBehaviour(double now_s, StepResult& out);
  bool stepExploration(double now_s, StepResult& out);
  bool stepHoleCoverage(double now_s, StepResult& out);
  bool stepInspection(double now_s, StepResult& out);
  void driveReturnHome(double now_s, StepResult& out);
  std::string gaveUp() const;

  void requestPlan(double now_s, Behaviour behaviour, SemanticId semantic, StepResult& out);
  void countFailure(double now_s, const std::string& reason);
  bool pathFailed(double now_s, StepResult& out, const PlanExchange::Path& path, const std::string& reason,
                  const std::string& abort_reason);
  void abandonPath(StepResult& out, const std::string& reason);
  static void hold(StepResult& out, const std::string& reason);
  void onNoGain(double now_s, Behaviour behaviour, StepResult& out);

  void setBehaviour(double now_s, Mode behaviour, SemanticId semantic, const std::string& reason);
  void chooseNext(double now_s, const std::string& reason);
  void finishExploration(double now_s, StepResult& out, const std::string& reason);
  bool waitForMeshes(double now_s, StepResult& out, const std::string& reason, std::string& unmeshed);
  void startSweep(double now_s, Sweep sweep, const std::string& reason);
  void finishSemanticPhase(double now_s, SemanticPhase phase, const std::string& reason);
  void finishInspectionTour(double now_s);
  void enterReturnHome(double now_s, StepResult& out, const std::string& reason);
  void finishMission(double now_s, StepResult& out, const std::string& reason);
  void abortMission(double now_s, StepResult& out, const std::string& reason);
  void endMission(double now_s, StepResult& out, Mode end, const std::string& reason, const std::string& end_reason);
  void recordMode(double now_s, const std::string& reason);

  bool started() const { return state_.behaviour != Mode::kIdle; }
  bool matchesCurrent(Behaviour behaviour, SemanticId semantic) const;
  SemanticRecord& active() { return state_.semantics.at(state_.active_semantic); }
  Vec3 robotOrHome() const { return budget_.where(state_.home); }
  double spare() const { return budget_.spare(state_, last_now_s_); }
  SemanticScheduler::SweepTime sweepTime() const { return {spare(), budget_.missionTimeLeft(state_, last_now_s_)}; }

  Params params_;
  MissionState state_;
  ServiceWatch watch_;
  PlanExchange exchange_;
  MissionBudget budget_;
  SemanticScheduler scheduler_;
  struct MeshWait {
    double since_s = 0.0;
    std::string reason;  // why exploration ended
  };
  std::optional<MeshWait> mesh_wait_;
  double last_now_s_ = 0.0;
  bool have_time_ = false;
  std::string last_event_;
};

}  // namespace swap::supervisor
