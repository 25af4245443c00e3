// The supervisor's vocabulary: modes, behaviours, the inputs the mission reacts to, the actions it
// asks for, its status and its tunables. Used by the state machine and its collaborators
// (mission_state.hpp, service_watch.hpp, plan_exchange.hpp, mission_budget.hpp,
// semantic_scheduler.hpp, timeline.hpp).
#pragma once

#include <array>
#include <cstddef>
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

/// Mission mode as reported in the status (swap::msgs::mission::MissionMode, value for value:
/// mission_types.cpp pins each to the IDL's, and their names come from the IDL's one table).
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

/// Planner behaviour of a plan request (swap::msgs::planner::Behaviour, pinned likewise).
enum class Behaviour : std::uint8_t { kExploration, kHoleCoverage, kInspection, kReturnHome };

/// Where a semantic is in its life (swap::msgs::mission::SemanticPhase, pinned likewise).
enum class SemanticPhase : std::uint8_t { kDetected, kHoleCoverage, kHolesDone, kInspection, kInspected };

/// Commands from the ground (swap::msgs::mission::CommandKind, pinned likewise).
enum class Command : std::uint8_t { kStart, kPause, kResume, kAbort, kReturnHome };

/// Outcome of a plan request (swap::msgs::planner::PlanStatus, pinned likewise).
enum class PlanStatus : std::uint8_t { kFound, kNoGain, kNoPath, kTimedOut, kMapNotReady, kInvalid };

/// What the vehicle reports about a path it was sent.
enum class PathProgress : std::uint8_t { kArrived, kRejected };

/// Services whose heartbeat the mission depends on.
enum class Service : std::uint8_t { kPlanner, kMapping, kVehicle };
inline constexpr std::size_t kServiceCount = 3;

/// Heartbeat liveness of a service.
enum class Liveness : std::uint8_t { kAlive, kLost };

/// Hole coverage or inspection: a behaviour with an active semantic.
inline bool isSemanticBehaviour(Mode mode) { return mode == Mode::kHoleCoverage || mode == Mode::kInspection; }
/// Exploration, hole coverage or inspection: the behaviours the failsafes interrupt.
inline bool isWorking(Mode mode) { return mode == Mode::kExploration || isSemanticBehaviour(mode); }
inline bool isTerminal(Mode mode) { return mode == Mode::kDone || mode == Mode::kAborted; }
/// The planner behaviour that serves a working mode (or return home).
inline std::optional<Behaviour> behaviourOf(Mode mode) {
  switch (mode) {
    case Mode::kExploration:
      return Behaviour::kExploration;
    case Mode::kHoleCoverage:
      return Behaviour::kHoleCoverage;
    case Mode::kInspection:
      return Behaviour::kInspection;
    case Mode::kReturnHome:
      return Behaviour::kReturnHome;
    default:
      return std::nullopt;
  }
}

std::string_view toString(Mode mode);
std::string_view toString(Behaviour behaviour);
std::string_view toString(SemanticPhase phase);
std::string_view toString(Command command);
std::string_view toString(PlanStatus status);
std::string_view toString(Service service);

/// Tunables of the mission; defaults follow the paper where it gives a value. All times in [s].
struct Params {
  double exploration_time_s = 20.0;            ///< T_e: exploration before semantic behaviours (paper exp.)
  double hole_coverage_time_s = 60.0;          ///< T_hc: hole coverage allotted to each semantic
  double mission_time_budget_s = 1850.0;       ///< total mission time (paper sim. run length)
  double return_home_reserve_s = 90.0;         ///< margin on top of the time-to-home estimate; keep it
                                               ///< above the worst-case planning delay (FAILSAFES.md)
  double homing_speed_mps = 1.0;               ///< [m/s] for the straight-line time-to-home bound
  double home_radius_m = 0.5;                  ///< [m] within this of home, return home is done
  double time_to_home_max_age_s = 30.0;        ///< older planner time-to-home estimates are ignored
  double hold_timeout_s = 10.0;                ///< lost heartbeat longer than this -> return home
  double planner_timeout_s = 15.0;             ///< no plan result within this -> failure
  double planning_time_budget_s = 10.0;        ///< planning time granted in each request (< timeout)
  double plan_retry_delay_s = 1.0;             ///< wait after a failure before re-requesting
  double map_not_ready_timeout_s = 30.0;       ///< map_not_ready tolerated this long before failing
  std::uint32_t max_consecutive_failures = 3;  ///< failures in a row before giving a behaviour up
  double path_timeout_factor = 3.0;            ///< a path must arrive within cost * factor + margin
  double path_timeout_margin_s = 30.0;         ///< see path_timeout_factor
  std::uint32_t min_semantic_faces = 20;       ///< smaller meshes are not worth hole coverage/inspection
  std::uint32_t min_holes_for_coverage = 1;    ///< holes (above the mesher's size threshold) needed
  double inspected_share_complete = 0.98;      ///< inspected share at which a semantic counts as done
  std::uint32_t max_inspection_passes = 3;     ///< tours per semantic and round: a tour planned on a
                                               ///< mesh that grew or on views that missed leaves faces
  double min_inspection_pass_gain = 0.02;      ///< a tour that raised the share less ends the passes
  double reopen_face_growth = 0.25;            ///< a finished semantic whose face count grows by this
                                               ///< share is reopened (0 disables)
  std::uint32_t max_residual_sweeps = 2;       ///< sweeps per semantic still below target once
                                               ///< nothing else is left (0 disables)
  /// Once nothing else is left, hole coverage rounds again (T_hc each) for a semantic whose T_hc
  /// ran out with holes left, before the sweeps (0 disables).
  std::uint32_t max_residual_hole_passes = 1;
  double min_sweep_time_s = 60.0;           ///< a sweep starts only with this much time to spare
                                            ///< beyond the way home and its reserve
  bool final_sweep = true;                  ///< after the residual sweeps, one more round for every
                                            ///< semantic not fully inspected, aiming at all faces
  /// While more than this share of mission_time_budget_s is left, a semantic below target gets
  /// further residual sweeps past max_residual_sweeps and the final sweep, as long as its last
  /// sweep raised its share and not all its open faces are judged unreachable (1: never; none
  /// either when max_residual_sweeps is 0).
  double sweep_on_while_budget_left = 1.0 / 3.0;
  double mesh_wait_s = 30.0;                ///< exploration done, semantics seen by mapping but not
                                            ///< meshed yet are waited for this long (0: never)
  std::uint32_t min_sighted_points = 100;   ///< points of a semantic mapping must have seen for it
  std::size_t max_timeline_entries = 2000;  ///< oldest mode changes are dropped beyond this

  /// Throws core::ParamError naming the config key of the first bad field (every range is
  /// declared here, once).
  void validate() const;
};

/// A semantic's mesh summary from the meshing service.
struct SemanticUpdate {
  SemanticId id = 0;             ///< 1..65535
  Vec3 centroid;                 ///< [m] mesh centroid
  std::uint32_t holes = 0;       ///< holes above the mesher's size threshold
  double inspected_share = 0.0;  ///< [-] 0..1 share of the mesh area inspected
  std::uint32_t faces = 0;       ///< mesh face count
};

/// The planner's answer to a request.
struct PlanResult {
  std::uint64_t request_id = 0;  ///< echoed from the request
  PlanStatus status = PlanStatus::kInvalid;
  double path_cost_s = 0.0;          ///< [s] estimated execution time of the path (found only)
  double compute_time_s = 0.0;       ///< [s] planner thinking time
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
  PlanRequest plan;           ///< kRequestPlan only
  std::uint64_t path_id = 0;  ///< kSendPath, kRetraceHome
  std::string reason;

  static Action of(Kind kind, std::string reason, std::uint64_t path_id = 0) {
    Action a;
    a.kind = kind;
    a.reason = std::move(reason);
    a.path_id = path_id;
    return a;
  }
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
  double hole_coverage_time_s = 0.0;    ///< total time spent in hole coverage of it
  double inspection_time_s = 0.0;       ///< total time spent in inspection of it
  std::uint32_t inspection_passes = 0;  ///< tours flown in the current round
  std::uint32_t reopen_count = 0;       ///< times it was reopened because its mesh grew
  std::uint32_t sweeps = 0;             ///< sweeps started: residual ones, then the final one
  std::uint32_t tours = 0;              ///< inspection tours flown
  std::uint32_t negative_gain_tours = 0;  ///< of those, tours after which its share was lower than before
  std::uint32_t unreachable_faces = 0;  ///< the planner's last count of faces no view inspects
  std::string last_reason;              ///< why its phase last changed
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
  std::uint64_t plan_failures = 0;  ///< counted failures (any behaviour)
  std::uint64_t planner_timeouts = 0;
  std::uint64_t paths_sent = 0;
  std::uint64_t paths_arrived = 0;
  std::uint64_t paths_rejected = 0;
  std::uint64_t path_timeouts = 0;
  std::uint64_t stale_results = 0;      ///< results/progress for ids not outstanding
  std::uint64_t discarded_results = 0;  ///< results that arrived after their behaviour ended
  std::uint64_t rejected_inputs = 0;    ///< invalid inputs and commands
  std::uint64_t dropped_timeline_entries = 0;
  double planner_compute_time_s = 0.0;  ///< sum of reported planner compute times
  double planned_path_cost_s = 0.0;     ///< sum of costs of the paths sent
};

/// Queryable mission status.
struct MissionStatus {
  Mode mode = Mode::kIdle;
  Mode resume_mode = Mode::kIdle;  ///< behaviour to go back to when paused / in hold
  SemanticId active_semantic = 0;  ///< 0 = none
  double mission_time_s = 0.0;     ///< since start
  double mission_time_left_s = 0.0;
  double time_to_home_s = 0.0;         ///< the estimate used by the return-home trigger
  double behaviour_time_left_s = 0.0;  ///< T_e / T_hc left; inspection and return home have no
                                       ///< budget of their own and report the mission's margin
  std::uint32_t consecutive_failures = 0;
  bool plan_outstanding = false;
  bool path_active = false;
  std::array<bool, kServiceCount> service_alive{};
  std::vector<SemanticStatus> semantics;  ///< by id
  Counters counters;
  std::string end_reason;  ///< why the mission is done / aborted / returning home
  std::string last_event;  ///< the last failure or notable event
  std::string detail;      ///< one line for humans
};

}  // namespace swap::supervisor
