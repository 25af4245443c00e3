// The supervisor's state file: the mission (MissionCheckpoint) and what the node keeps beside it
// (flown path, way home, progress history, compute time), as versioned JSON written atomically.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/json_state.hpp"
#include "supervisor/mission_state.hpp"

namespace swap::supervisor {

/// A state file that cannot be read; the message names the file and the first bad field.
using CheckpointError = core::StateFileError;

struct SupervisorCheckpoint {
  struct Pose {
    double x = 0, y = 0, z = 0, yaw = 0;
  };
  struct Progress {
    double mission_time_s = 0, semantic_coverage = 0, explored_volume_m3 = 0;
  };
  MissionCheckpoint mission;
  std::vector<Pose> flown;    ///< decimated trajectory
  std::vector<Pose> retrace;  ///< the same with loops cut: the way home without a planner
  std::vector<Progress> history;
  double compute_total_s = 0;
  std::array<double, 4> compute_by_behaviour_s{};
  std::map<SemanticId, std::pair<double, double>> semantic_area;  ///< inspected, total [m^2]
};

// 2: residual sweeps, 3: the final sweep, 4: hole rounds again, 5: semantics seen without a mesh
inline constexpr int kCheckpointVersion = 6;

/// JSON text of a checkpoint (format "swap-supervisor-checkpoint", version kCheckpointVersion).
std::string encodeCheckpoint(const SupervisorCheckpoint& checkpoint);
/// Parses and checks types, ranges and sizes; throws CheckpointError naming the bad field.
SupervisorCheckpoint decodeCheckpoint(const std::string& text);

/// Writes crash-safely (core::writeFileAtomically): on failure the previous file stays and
/// core::FileError says why.
void saveCheckpoint(const std::string& path, const SupervisorCheckpoint& checkpoint);
/// The checkpoint in `path`, or nullopt when there is none; throws CheckpointError when the file
/// is unreadable or invalid.
std::optional<SupervisorCheckpoint> loadCheckpoint(const std::string& path);

}  // namespace swap::supervisor
