// Ground-truth metrics over time (coverage, distance, collisions) and the run summary files.
#pragma once

#include "sim/coverage.hpp"
#include "sim/world.hpp"

#include <map>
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
  double l_max_m = 0.0;
  uint64_t seed = 0;
  std::vector<SemanticInfo> semantics;
  std::map<int32_t, SemanticCoverage> per_semantic;
  std::map<std::string, double> wall_s;  ///< where the wall time went: "total", parts waited or worked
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
