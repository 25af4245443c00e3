// The simulator's state file: the vehicle, sensor schedules and the ground-truth metric (surface
// seen, metrics series), so that a killed swap_sim comes back where it was, as a robot's driver
// restarts while its autopilot holds. Versioned JSON, written atomically.
#pragma once

#include "sim/metrics.hpp"
#include "sim/vehicle.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swap::sim {

constexpr uint64_t kSimCheckpointVersion = 1;

struct SimCheckpoint {
  std::string world;               ///< the world file it belongs to
  uint64_t surface_elements = 0;   ///< of that world's coverage metric: a changed world is refused
  double taken_at_s = 0.0;         ///< [s sim] when the vehicle was in this state
  double resume_at_s = 0.0;        ///< [s sim] no clock beyond this went out before the next checkpoint
  VehicleState vehicle;
  uint64_t scan_seq = 0, state_seq = 0;
  double next_scan_s = 0.0, next_frame_s = 0.0, next_state_s = 0.0;
  double explored_volume_m3 = 0.0;
  std::vector<uint32_t> seen;      ///< surface elements seen, ascending
  std::vector<MetricsSample> samples;
};

/// JSON text (format "swap-sim-checkpoint"); seen elements as [first, count] runs.
std::string encodeSimCheckpoint(const SimCheckpoint& checkpoint);
/// Parses and checks types, ranges and sizes; throws core::StateFileError naming the bad field.
SimCheckpoint decodeSimCheckpoint(const std::string& text);
/// Writes crash-safely; core::FileError on failure (the previous file stays).
void saveSimCheckpoint(const std::string& path, const SimCheckpoint& checkpoint);
/// The checkpoint in `path`, nullopt if there is none; core::StateFileError if it is invalid.
std::optional<SimCheckpoint> loadSimCheckpoint(const std::string& path);

}  // namespace swap::sim
