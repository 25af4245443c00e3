// The mission supervisor's behaviour switching (SWAP paper, section III, Algorithms 1 and 2) and
// failsafes, as a pure state machine: every call takes the current time `now_s`, mutates the
// state and returns the actions the DDS node must carry out. No clocks, threads or I/O inside.
//
// Behaviours: exploration for T_e, then hole coverage semantic by semantic (closest first, T_hc
// each), then inspection semantic by semantic (closest uninspected first; another tour while the
// last one raised the inspected share by min_inspection_pass_gain, up to max_inspection_passes;
// a semantic whose planning fails max_consecutive_failures times is retried once after all the
// others), then exploration again. A semantic with holes detected during inspection is served after the
// current tour (Algorithm 2's loop condition). Where the time left would not cover another tour
// and the first tours of the semantics still waiting (estimated from the inspection time per face
// so far), the further tours wait until those are flown. When exploration has nothing left while
// mapping has seen semantics that meshing has not reported yet (it may run off-board, behind a
// slow link), the robot hovers up to mesh_wait_s for their meshes. When exploration has nothing left and every semantic
// has had its tours, the time left goes to another hole coverage round of each semantic whose T_hc
// ran out with holes left, then to residual sweeps of the semantics still below target
// (the planner searches harder for views of the faces left), then to a final sweep over every
// semantic not yet fully inspected (closest first, one round each, aiming at all its faces), then
// home; the end reason names the faces the planner judged unreachable. Budgets are checked
// between path segments, never mid-segment; the return-home trigger and the failsafes act
// immediately. See FAILSAFES.md.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swap::supervisor {

/// Semantic id as on the wire; 0 means "no semantic".
using SemanticId = std::uint16_t;

/// A position in the map frame [m].
struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

/// Mission mode as reported in the status (mirrors swap::msgs::mission::MissionMode).
enum class Mode : std::uint8_t {
  kIdle,
  kExploration,
  kHoleCoverage,
  kInspection,
  kPaused,
  kHold,
  kReturnHome,
  kDone,
  kAborted
};

/// Planner behaviour of a plan request (mirrors swap::msgs::planner::Behaviour).
enum class Behaviour : std::uint8_t { kExploration, kHoleCoverage, kInspection, kReturnHome };

/// Where a semantic is in its life (mirrors swap::msgs::mission::SemanticPhase).
enum class SemanticPhase : std::uint8_t { kDetected, kHoleCoverage, kHolesDone, kInspection, kInspected };

/// Commands from the ground (mirrors swap::msgs::mission::CommandKind).
enum class Command : std::uint8_t { kStart, kPause, kResume, kAbort, kReturnHome };

/// Outcome of a plan request (mirrors swap::msgs::planner::PlanStatus).
enum class PlanStatus : std::uint8_t { kFound, kNoGain, kNoPath, kTimedOut, kMapNotReady, kInvalid };

/// What the vehicle reports about a path it was sent.
enum class PathProgress : std::uint8_t { kArrived, kRejected };

/// Services whose heartbeat the mission depends on.
enum class Service : std::uint8_t { kPlanner, kMapping, kVehicle };
inline constexpr std::size_t kServiceCount = 3;

/// Heartbeat liveness of a service.
enum class Liveness : std::uint8_t { kAlive, kLost };

std::string_view toString(Mode mode);
std::string_view toString(Behaviour behaviour);
std::string_view toString(SemanticPhase phase);
std::string_view toString(Command command);
std::string_view toString(PlanStatus status);
std::string_view toString(Service service);

/// Tunables of the mission; defaults follow the paper where it gives a value. All times in [s].
struct Params {
  double exploration_time_s = 20.0;         ///< T_e: exploration before semantic behaviours (paper exp.)
  double hole_coverage_time_s = 60.0;       ///< T_hc: hole coverage allotted to each semantic
  double mission_time_budget_s = 1850.0;    ///< total mission time (paper sim. run length)
  double return_home_reserve_s = 90.0;      ///< margin on top of the time-to-home estimate; keep it
                                            ///< above the worst-case planning delay (FAILSAFES.md)
  double homing_speed_mps = 1.0;            ///< [m/s] for the straight-line time-to-home bound
  double home_radius_m = 0.5;               ///< [m] within this of home, return home is done
  double time_to_home_max_age_s = 30.0;     ///< older planner time-to-home estimates are ignored
  double hold_timeout_s = 10.0;             ///< lost heartbeat longer than this -> return home
  double planner_timeout_s = 15.0;          ///< no plan result within this -> failure
  double planning_time_budget_s = 10.0;     ///< planning time granted in each request (< timeout)
  double plan_retry_delay_s = 1.0;          ///< wait after a failure before re-requesting
  double map_not_ready_timeout_s = 30.0;    ///< map_not_ready tolerated this long before failing
  std::uint32_t max_consecutive_failures = 3;  ///< failures in a row before giving a behaviour up
  double path_timeout_factor = 3.0;         ///< a path must arrive within cost * factor + margin
  double path_timeout_margin_s = 30.0;      ///< see path_timeout_factor
  std::uint32_t min_semantic_faces = 20;    ///< smaller meshes are not worth hole coverage/inspection
  std::uint32_t min_holes_for_coverage = 1; ///< holes (above the mesher's size threshold) needed
  double inspected_share_complete = 0.98;   ///< inspected share at which a semantic counts as done
  std::uint32_t max_inspection_passes = 3;  ///< tours per semantic and round: a tour planned on a
                                            ///< mesh that grew or on views that missed leaves faces
  double min_inspection_pass_gain = 0.02;   ///< a tour that raised the share less ends the passes
  double reopen_face_growth = 0.25;         ///< a finished semantic whose face count grows by this
                                            ///< share is reopened (0 disables)
  std::uint32_t max_residual_sweeps = 2;    ///< sweeps per semantic still below target once
                                            ///< nothing else is left (0 disables)
  /// Once nothing else is left, hole coverage rounds again (T_hc each) for a semantic whose T_hc
  /// ran out with holes left, before the sweeps (0 disables).
  std::uint32_t max_residual_hole_passes = 1;
  double min_sweep_time_s = 60.0;           ///< a sweep starts only with this much time to spare
                                            ///< beyond the way home and its reserve
  bool final_sweep = true;                  ///< after the residual sweeps, one more round for every
                                            ///< semantic not fully inspected, aiming at all faces
  double mesh_wait_s = 30.0;                ///< exploration done, semantics seen by mapping but not
                                            ///< meshed yet are waited for this long (0: never)
  std::uint32_t min_sighted_points = 100;   ///< points of a semantic mapping must have seen for it
  std::size_t max_timeline_entries = 2000;  ///< oldest mode changes are dropped beyond this

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// A semantic's mesh summary from the meshing service.
struct SemanticUpdate {
  SemanticId id = 0;               ///< 1..65535
  Vec3 centroid;                   ///< [m] mesh centroid
  std::uint32_t holes = 0;         ///< holes above the mesher's size threshold
  double inspected_share = 0.0;    ///< [-] 0..1 share of the mesh area inspected
  std::uint32_t faces = 0;         ///< mesh face count
};

/// The planner's answer to a request.
struct PlanResult {
  std::uint64_t request_id = 0;    ///< echoed from the request
  PlanStatus status = PlanStatus::kInvalid;
  double path_cost_s = 0.0;        ///< [s] estimated execution time of the path (found only)
  double compute_time_s = 0.0;     ///< [s] planner thinking time
  std::uint32_t residual_faces = 0;  ///< inspection: faces no collision-free view inspects
  std::string reason{};              ///< the planner's detail on a failure (may be empty)
};

/// A plan request to send to the planner.
struct PlanRequest {
  std::uint64_t request_id = 0;
  Behaviour behaviour = Behaviour::kExploration;
  SemanticId semantic = 0;              ///< for hole coverage and inspection; 0 otherwise
  double planning_time_budget_s = 0.0;  ///< planning time allowed
  double behaviour_time_left_s = 0.0;   ///< left in the behaviour's budget, for the planner's horizon
  double mission_time_left_s = 0.0;     ///< for the planner's own return-home decisions
  std::uint32_t effort = 0;             ///< inspection: 0 normal, n = the n-th residual sweep
};

/// One thing the node must do.
struct Action {
  enum class Kind : std::uint8_t {
    kRequestPlan,     ///< send `plan` to the planner
    kSendPath,        ///< send the path of plan result `path_id` to the vehicle
    kHold,            ///< stop and hover where you are
    kRetraceHome,     ///< planner unavailable: fly home along known free space (e.g. the flown
                      ///< trajectory reversed) as path `path_id`
    kMissionDone,     ///< mission finished (`reason`)
    kMissionAborted,  ///< mission aborted (`reason`); terminal
  };
  Kind kind = Kind::kHold;
  PlanRequest plan;          ///< kRequestPlan only
  std::uint64_t path_id = 0; ///< kSendPath, kRetraceHome
  std::string reason;
};

std::string_view toString(Action::Kind kind);

/// What one call produced. A rejected input changes nothing but time-driven checks.
struct StepResult {
  std::vector<Action> actions;
  bool accepted = true;
  std::string rejection;  ///< why, when !accepted
};

/// Per-semantic status.
struct SemanticStatus {
  SemanticId id = 0;
  SemanticPhase phase = SemanticPhase::kDetected;
  Vec3 centroid;
  std::uint32_t holes = 0;
  std::uint32_t faces = 0;
  double inspected_share = 0.0;
  double hole_coverage_time_s = 0.0;  ///< total time spent in hole coverage of it
  double inspection_time_s = 0.0;     ///< total time spent in inspection of it
  std::uint32_t inspection_passes = 0; ///< tours flown in the current round
  std::uint32_t reopen_count = 0;     ///< times it was reopened because its mesh grew
  std::uint32_t sweeps = 0;           ///< sweeps started: residual ones, then the final one
  std::uint32_t unreachable_faces = 0;  ///< the planner's last count of faces no view inspects
  std::string last_reason;            ///< why its phase last changed
};

/// One mode change of the timeline.
struct ModeChange {
  double time_s = 0.0;  ///< the `now_s` of the call that caused it
  Mode mode = Mode::kIdle;
  SemanticId semantic = 0;
  std::string reason;
};

/// Event counters, for the status and the logs.
struct Counters {
  std::uint64_t plan_requests = 0;
  std::uint64_t plans_found = 0;
  std::uint64_t plan_failures = 0;       ///< counted failures (any behaviour)
  std::uint64_t planner_timeouts = 0;
  std::uint64_t paths_sent = 0;
  std::uint64_t paths_arrived = 0;
  std::uint64_t paths_rejected = 0;
  std::uint64_t path_timeouts = 0;
  std::uint64_t stale_results = 0;       ///< results/progress for ids not outstanding
  std::uint64_t discarded_results = 0;   ///< results that arrived after their behaviour ended
  std::uint64_t rejected_inputs = 0;     ///< invalid inputs and commands
  std::uint64_t dropped_timeline_entries = 0;
  double planner_compute_time_s = 0.0;   ///< sum of reported planner compute times
  double planned_path_cost_s = 0.0;      ///< sum of costs of the paths sent
};

/// Queryable mission status.
struct MissionStatus {
  Mode mode = Mode::kIdle;
  Mode resume_mode = Mode::kIdle;     ///< behaviour to go back to when paused / in hold
  SemanticId active_semantic = 0;     ///< 0 = none
  double mission_time_s = 0.0;        ///< since start
  double mission_time_left_s = 0.0;
  double time_to_home_s = 0.0;        ///< the estimate used by the return-home trigger
  double behaviour_time_left_s = 0.0; ///< T_e / T_hc left; inspection and return home have no
                                      ///< budget of their own and report the mission's margin
  std::uint32_t consecutive_failures = 0;
  bool plan_outstanding = false;
  bool path_active = false;
  std::array<bool, kServiceCount> service_alive{};
  std::vector<SemanticStatus> semantics;  ///< by id
  Counters counters;
  std::string end_reason;             ///< why the mission is done / aborted / returning home
  std::string last_event;             ///< the last failure or notable event
  std::string detail;                 ///< one line for humans
};

/// The durable part of a mission: what a supervisor restarted mid-mission needs to go on with it
/// (MissionStateMachine::checkpoint / restore). What was in flight (the outstanding request, the
/// path being flown) is not kept: the restored mission holds and then asks again.
struct MissionCheckpoint {
  struct Semantic {
    SemanticStatus status;
    double hole_time_this_round_s = 0.0;
    std::uint32_t faces_when_finished = 0;
    double share_before_tour = 0.0;
    bool deferred = false;
    bool sweeping = false;
    bool tours_later = false;
    bool final_swept = false;
    bool holes_timed_out = false;
    std::uint32_t residual_hole_passes = 0;
  };
  struct Sighting {  ///< a semantic mapping has seen that has no mesh yet
    SemanticId id = 0;
    std::uint64_t points = 0;
    bool given_up = false;  ///< its mesh was waited for once (mesh_wait_s) in vain
  };
  double taken_at_s = 0.0;         ///< time of the machine's last call
  double start_time_s = 0.0;       ///< mission start
  Vec3 home;
  Mode behaviour = Mode::kIdle;    ///< the behaviour (never kPaused or kHold)
  bool paused = false;
  SemanticId active_semantic = 0;
  double exploration_elapsed_s = 0.0;
  std::uint64_t next_id = 1;       ///< request and path ids go on from here
  bool use_retrace = false;
  std::vector<Semantic> semantics;
  std::vector<Sighting> sightings;
  std::vector<ModeChange> timeline;
  Counters counters;
  std::string end_reason;
};

/// The mission supervisor's state machine. Not thread-safe; one caller drives it.
class MissionStateMachine {
 public:
  /// Throws std::invalid_argument if the params are invalid.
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
  /// Heartbeat liveness change of a service.
  StepResult onHeartbeat(double now_s, Service service, Liveness liveness);
  /// The planner side's time-to-home estimate [s] (along its graph).
  StepResult onTimeToHomeEstimate(double now_s, double time_to_home_s);
  /// Time passes: timeouts, retries and the return-home trigger. Call it regularly (e.g. 10 Hz).
  StepResult tick(double now_s);

  /// The mission so far, for persistence; only meaningful once started.
  MissionCheckpoint checkpoint() const;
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
  const std::vector<ModeChange>& timeline() const { return timeline_; }
  const Params& params() const { return params_; }

 private:
  struct SemanticRecord {
    SemanticStatus status;
    double hole_time_this_round_s = 0.0;  // T_hc budget use; reset when reopened
    std::uint32_t faces_when_finished = 0;
    double share_before_tour = 0.0;       // inspected share when the current tour was started
    bool deferred = false;                // inspection failed from where the robot was: retry last
    bool sweeping = false;                // the current inspection round is a sweep (residual or final)
    bool tours_later = false;             // its further tours wait for the others' first ones
    bool final_swept = false;             // has had (or is in) the mission's final sweep
    bool holes_timed_out = false;         // its last hole coverage round ended on T_hc, holes left
    std::uint32_t residual_hole_passes = 0;  // hole coverage rounds started again at the end
  };
  struct Outstanding {
    std::uint64_t id = 0;
    Behaviour behaviour = Behaviour::kExploration;
    SemanticId semantic = 0;
    double sent_at_s = 0.0;
  };
  struct ActivePath {
    std::uint64_t id = 0;
    Behaviour behaviour = Behaviour::kExploration;
    SemanticId semantic = 0;
    double deadline_s = 0.0;
    bool retrace = false;
  };
  struct ServiceHealth {
    bool seen_alive = false;
    bool lost = true;
    double lost_since_s = 0.0;
  };

  bool begin(double now_s, StepResult& out);
  StepResult finish(double now_s, StepResult out);
  StepResult reject(double now_s, StepResult out, std::string reason);

  void checkTimers(double now_s, StepResult& out);
  void drive(double now_s, StepResult& out);
  bool stepBehaviour(double now_s, StepResult& out);
  void driveReturnHome(double now_s, StepResult& out);

  void requestPlan(double now_s, Behaviour behaviour, SemanticId semantic, StepResult& out);
  void countFailure(double now_s, const std::string& reason);
  void abandonPath(StepResult& out, const std::string& reason);
  static void hold(StepResult& out, const std::string& reason);

  void setBehaviour(double now_s, Mode behaviour, SemanticId semantic, const std::string& reason);
  void chooseNext(double now_s, const std::string& reason);
  void finishExploration(double now_s, StepResult& out, const std::string& reason);
  void finishSemanticPhase(double now_s, SemanticPhase phase, const std::string& reason);
  void finishInspectionTour(double now_s);
  void enterReturnHome(double now_s, StepResult& out, const std::string& reason);
  void finishMission(double now_s, StepResult& out, const std::string& reason);
  void abortMission(double now_s, StepResult& out, const std::string& reason);
  void recordMode(double now_s, const std::string& reason);

  bool isFlyingBehaviour() const;
  bool anyServiceLost() const;
  bool wantsHoleCoverage(const SemanticRecord& record) const;
  bool wantsInspection(const SemanticRecord& record) const;
  bool hasPendingSemanticWork() const;
  /// Semantics seen by mapping (min_sighted_points) without a mesh yet, not given up on.
  std::vector<SemanticId> awaitedMeshes() const;
  std::optional<SemanticId> closest(bool for_hole_coverage) const;
  struct Sweep {
    enum class Kind : std::uint8_t {
      kHoles,     // hole coverage again: T_hc ran out with holes left
      kResidual,  // inspection of a semantic below target
      kFinal,     // the final inspection round over every semantic below 100 %
    };
    SemanticId id = 0;
    Kind kind = Kind::kResidual;
  };
  /// The next sweep due, if the time to spare allows one (or regardless, to tell why none came).
  std::optional<Sweep> sweepCandidate(bool ignore_time = false) const;
  void startSweep(double now_s, Sweep sweep, const std::string& reason);
  /// The inspected share at which the semantic's current inspection round ends.
  double roundTarget(const SemanticRecord& record) const;
  std::string belowTargetSummary() const;
  double spareTimeS() const;
  std::optional<std::string> deferTours(SemanticId id) const;
  double timeToHomeS() const;
  double missionTimeLeftS() const;
  double behaviourTimeLeftS() const;
  bool matchesCurrent(Behaviour behaviour, SemanticId semantic) const;
  void settle(SemanticRecord& record) const;

  Params params_;
  Mode behaviour_ = Mode::kIdle;  // idle, exploration, hole coverage, inspection, return home, done, aborted
  bool paused_ = false;
  SemanticId active_semantic_ = 0;
  std::array<ServiceHealth, kServiceCount> services_{};
  std::map<SemanticId, SemanticRecord> semantics_;
  struct Sighting {
    std::uint64_t points = 0;
    bool given_up = false;  // waited for mesh_wait_s once without a mesh
  };
  std::map<SemanticId, Sighting> sighted_;  // seen by mapping, no mesh yet
  struct MeshWait {
    double since_s = 0.0;
    std::string reason;  // why exploration ended
  };
  std::optional<MeshWait> mesh_wait_;

  std::optional<Outstanding> outstanding_;
  std::optional<ActivePath> path_;
  std::uint32_t consecutive_failures_ = 0;
  std::uint32_t fallback_failures_ = 0;
  bool use_retrace_ = false;      // return home gave up on the planner
  double retry_not_before_s_ = 0.0;
  std::optional<double> map_not_ready_since_s_;
  std::uint64_t next_id_ = 1;

  double exploration_elapsed_s_ = 0.0;
  bool started_ = false;
  double start_time_s_ = 0.0;
  double last_now_s_ = 0.0;
  bool have_time_ = false;
  std::optional<Vec3> robot_;
  Vec3 home_;
  std::optional<std::pair<double, double>> planner_time_to_home_;  // (value, received at)

  std::vector<ModeChange> timeline_;
  Mode last_recorded_mode_ = Mode::kIdle;
  SemanticId last_recorded_semantic_ = 0;
  Counters counters_;
  std::string end_reason_;
  std::string last_event_;
  std::string last_failure_;  // the latest failed plan, for the reason a behaviour gives up
};

}  // namespace swap::supervisor
