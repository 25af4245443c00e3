// Ground-truth metrics over time (coverage, distance, collisions) and the run summary files.
#pragma once

#include "sim/coverage.hpp"
#include "sim/world.hpp"

#include <map>
#include <optional>
#include <utility>
#include <string>
#include <vector>

namespace swap::sim {

/// One row of the metrics time series.
struct MetricsSample {
  double t_s = 0.0;
  double coverage_fraction = 0.0;  ///< [0, 1]
  double distance_m = 0.0;
  uint32_t collisions = 0;
};

/// Everything summary.json holds.
struct RunSummary {
  std::string world;
  std::string path;
  std::string mode;                ///< e.g. "waypoints", "trajectory"
  bool completed = false;
  double duration_s = 0.0;
  double distance_m = 0.0;
  uint32_t collisions = 0;
  bool start_in_collision = false;
  double coverage_fraction = 0.0;
  size_t camera_frames = 0;
  double camera_rate_hz = 0.0;
  double lidar_rate_hz = 0.0;
  std::string sensor;  ///< the range sensor's name (sensor.yaml's, or a preset's)
  /// With an odometry error: the drift at the end, over the distance flown since it began.
  struct Odometry {
    double distance_m = 0, position_error_m = 0, yaw_error_deg = 0;
  };
  std::optional<Odometry> odometry;
  double l_max_m = 0.0;
  uint64_t seed = 0;
  std::vector<SemanticInfo> semantics;
  std::map<int32_t, SemanticCoverage> per_semantic;
  std::map<std::string, double> wall_s;  ///< where the wall time went: "total", parts waited or worked
  std::string vehicle = "direct";        ///< direct | px4 (the emulated PX4 flew it)
  uint32_t geofence_violations = 0;      ///< times the vehicle left the bounds by more than the margin
  /// The emulated PX4's account (vehicle px4).
  struct Px4 {
    std::string release;
    uint32_t offboard_entries = 0, failsafes = 0;
    uint64_t setpoints_while_released = 0;
    double last_setpoint_after_release_s = 0;  ///< the latest of those, after PX4 left offboard
    std::vector<double> failsafe_delays_s;  ///< per offboard failsafe: since the stream's last message
    std::vector<std::pair<double, std::string>> events;
    /// Wall-time intervals between the companion's setpoints: count, p50, p99, max [ms], silences.
    std::size_t setpoint_intervals = 0, setpoint_gaps = 0;
    double setpoint_interval_p50_ms = 0, setpoint_interval_p99_ms = 0, setpoint_interval_max_ms = 0;
  };
  std::optional<Px4> px4;
};

/// Time series of metrics samples.
class MetricsLog {
 public:
  void add(const MetricsSample& s) { samples_.push_back(s); }
  /// Replaces the series (a restored checkpoint).
  void restore(std::vector<MetricsSample> samples) { samples_ = std::move(samples); }
  const std::vector<MetricsSample>& samples() const { return samples_; }
  /// Writes `t,coverage_percent,distance_m,collisions`; throws std::runtime_error if it cannot.
  void writeCsv(const std::string& path) const;

 private:
  std::vector<MetricsSample> samples_;
};


/// JSON text of a summary (one object, per-semantic list sorted by id).
std::string summaryJson(const RunSummary& s);
/// Writes summaryJson to a file; throws std::runtime_error if it cannot.
void writeSummaryJson(const RunSummary& s, const std::string& path);

}  // namespace swap::sim
