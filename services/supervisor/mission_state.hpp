#pragma once
// The durable part of a mission: everything a supervisor restarted mid-mission needs to go on
// with it. MissionStateMachine holds one; its checkpoint() is a copy and its restore() takes one
// back after validate(). A new durable field goes here and into its codec (mission_checkpoint.cpp).
// What was in flight (the outstanding request, the path being flown, the services' liveness) is
// not kept: the restored mission holds and then asks again.

#include <cstdint>
#include <map>
#include <string>

#include "supervisor/mission_types.hpp"
#include "supervisor/timeline.hpp"

namespace swap::supervisor {

/// A semantic as the mission knows it: its status and where its current round stands.
struct SemanticRecord {
  SemanticStatus status;
  double hole_time_this_round_s = 0.0;     ///< T_hc budget use; reset when reopened
  std::uint32_t faces_when_finished = 0;   ///< its face count when its last phase ended
  double share_before_tour = 0.0;          ///< inspected share when the current tour was started
  bool deferred = false;                   ///< inspection failed from where the robot was: retry last
  bool sweeping = false;                   ///< the current inspection round is a sweep (residual or final)
  bool tours_later = false;                ///< its further tours wait for the others' first ones
  bool final_swept = false;                ///< has had (or is in) the mission's final sweep
  bool holes_timed_out = false;            ///< its last hole coverage round ended on T_hc, holes left
  std::uint32_t residual_hole_passes = 0;  ///< hole coverage rounds started again at the end
  double share_at_sweep_start = 0.0;       ///< inspected share when its latest sweep began
};

/// A semantic mapping has seen that meshing has not reported yet.
struct Sighting {
  std::uint64_t points = 0;  ///< points mapping forwarded of it
  bool given_up = false;     ///< its mesh was waited for once (mesh_wait_s) in vain
};

struct MissionState {
  double start_time_s = 0.0;     ///< mission start (mission clock)
  Vec3 home;                     ///< the robot's position at start
  Mode behaviour = Mode::kIdle;  ///< idle, a behaviour, done or aborted (never paused or hold)
  bool paused = false;
  SemanticId active_semantic = 0;
  double exploration_elapsed_s = 0.0;  ///< of T_e, while exploring
  std::uint64_t next_id = 1;           ///< request and path ids go on from here
  bool use_retrace = false;            ///< return home gave up on the planner
  std::map<SemanticId, SemanticRecord> semantics;
  std::map<SemanticId, Sighting> sightings;  ///< seen by mapping, no mesh yet
  Timeline timeline;
  Counters counters;
  std::string end_reason;

  /// Throws std::invalid_argument naming the first field that makes no sense for a state taken
  /// at `taken_at_s` and taken up at `now_s` (a checkpoint from another run, a corrupt file).
  void validate(double taken_at_s, double now_s) const;
};

/// What persistence keeps: the state and when it was taken.
struct MissionCheckpoint {
  double taken_at_s = 0.0;  ///< time of the machine's last call
  MissionState mission;
};

}  // namespace swap::supervisor
