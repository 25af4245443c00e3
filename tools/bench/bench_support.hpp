#pragma once
// The support library every swap_bench_* builds from (tools/bench): statistics, timing, JSON
// output (nlohmann::ordered_json), the default world's file, and the simulator's lidar as a scan
// source for the mapping core. Benchmarks print one JSON object on stdout and are never CTest
// tests; their command lines are CLI11 (core/cli.hpp).

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/cli.hpp"
#include "mapping/cloud_filter.hpp"
#include "mapping/integrator.hpp"
#include "mapping/synthetic_scene.hpp"
#include "sim/lidar.hpp"
#include "sim/ray_caster.hpp"
#include "sim/world.hpp"

namespace swap::bench {

using Clock = std::chrono::steady_clock;

inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}
inline double median(const std::vector<double>& v) { return quantile(v, 0.5); }
inline double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
/// CPU time [ms] of the calling thread.
inline double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}
/// Process CPU time [ms] (all threads): robust to other load on the machine, unlike wall time.
inline double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

/// The default world (the paper's plant), from the data directory as the services find it.
std::string defaultWorldFile();

/// Command lines (CLI11): shows the defaults in --help and accepts --json (JSON is the only
/// output; `tools/swap bench NAME --json`). Call first, before adding the options.
void addCommonOptions(CLI::App& app);
/// --world PATH: an existing world file; `world_file` holds the default (defaultWorldFile()).
CLI::Option* addWorldOption(CLI::App& app, std::string& world_file);
/// Checks for a number >= min, with a readable message (the old clamps as usage errors).
CLI::Validator atLeast(int min);
CLI::Validator atLeast(double min);
/// Checks for a number > min (strictly), with a readable message.
CLI::Validator greaterThan(double min);

/// A benchmark's JSON object: keys stay in the order they are set.
using Json = nlohmann::ordered_json;

/// v rounded to `decimals` places, as printf("%.<decimals>f") printed it, as a JSON number: an
/// integer for decimals <= 0; null if not finite.
Json rounded(double v, int decimals);
/// v rounded to `digits` significant digits, as printf("%.<digits>g") and the default ostream
/// format (6) printed it, as a JSON number; null if not finite.
Json significant(double v, int digits);
/// Prints j and a newline on stdout: one line, or with `indent` spaces per level (>= 0). Bytes
/// that are not UTF-8 (say in a file name) are replaced, not thrown on.
void printJson(const Json& j, int indent = -1);

/// Lidar poses: the start pose, then poses on an ellipse around the world centre at flight
/// heights, kept if in view of the start.
inline std::vector<Eigen::Isometry3d> lidarPoses(const sim::World& world, const sim::RayCaster& caster, size_t scans) {
  std::vector<Eigen::Isometry3d> poses{world.start.toIsometry()};
  const Eigen::Vector3d c = world.bounds.center(), e = 0.5 * world.bounds.sizes();
  for (size_t i = 1; poses.size() < scans && i < 50 * scans; ++i) {
    const double a = 2 * M_PI * double(i) / double(scans);
    const Eigen::Vector3d p(c.x() + 0.6 * e.x() * std::cos(a), c.y() + 0.6 * e.y() * std::sin(a),
                            world.bounds.min().z() + 1.5 + 2.0 * double(i % 3));
    const Eigen::Vector3f from = world.start.position().cast<float>(), to = p.cast<float>();
    if (caster.occluded({from, (to - from).normalized(), (to - from).norm()})) continue;
    poses.push_back(sim::Pose4::fromPositionYaw(p, a).toIsometry());
  }
  return poses;
}

/// Lidar poses of a flight: from the start towards the world centre at `speed_mps`, one scan per
/// 1 / `rate_hz` s (a 10 Hz lidar at 2 m/s: 0.2 m apart), turning 90 degrees before obstacles.
inline std::vector<Eigen::Isometry3d> flightPoses(const sim::World& world, const sim::RayCaster& caster, size_t scans,
                                                  double rate_hz = 10.0, double speed_mps = 2.0) {
  Eigen::Vector3d p = world.start.position();
  Eigen::Vector3d dir = world.bounds.center() - p;
  dir.z() = 0;
  dir = dir.norm() > 1e-6 ? dir.normalized() : Eigen::Vector3d::UnitX();
  const double step = speed_mps / rate_hz;
  std::vector<Eigen::Isometry3d> poses;
  for (int turns = 0; poses.size() < scans && turns < 4;) {
    poses.push_back(sim::Pose4::fromPositionYaw(p, std::atan2(dir.y(), dir.x())).toIsometry());
    const Eigen::Vector3f from = p.cast<float>(), ahead = dir.cast<float>();
    if (caster.occluded({from, ahead, float(step + 1.5)}) || !world.bounds.contains(p + (step + 1.5) * dir)) {
      dir = Eigen::Vector3d(-dir.y(), dir.x(), 0.0);  // turn left
      ++turns;
      continue;
    }
    turns = 0;
    p += step * dir;
  }
  return poses;
}

/// A SegmentedScan as the mapping core's RawCloud: no-return points just beyond max range.
inline mapping::RawCloud toRawCloud(const sim::SegmentedScan& s, double max_range_m) {
  mapping::RawCloud raw;
  const auto o = s.sensor_pose.translation();
  raw.origin = octomap::point3d(float(o.x()), float(o.y()), float(o.z()));
  const float max_range = float(max_range_m);
  raw.points.reserve(s.size());
  for (size_t k = 0; k < s.size(); ++k) {
    octomap::point3d p(s.points[k].x(), s.points[k].y(), s.points[k].z());
    if (s.no_return[k]) p = raw.origin + (p - raw.origin) * (1.001f * max_range / float((p - raw.origin).norm()));
    raw.points.push_back(p);
    raw.flags.push_back(s.no_return[k] ? mapping::kPointNoReturn : mapping::kPointHit);
    raw.semantic_ids.push_back(s.semantic_ids[k]);
  }
  return raw;
}

/// A map of a world built from simulated scans as swap_mapping builds it (its filter and
/// integrator), for the planners' benchmarks.
class WorldMap {
 public:
  WorldMap(const sim::World& world, double max_range_m, double resolution)
      : params_(filterParams(world, max_range_m)), filter_(params_), tree_(resolution), integrator_(tree_, params_.bounds) {}
  /// Integrates one scan; a rejected scan is reported on stderr.
  void integrate(const sim::SegmentedScan& scan) {
    mapping::ValidatedCloud cloud;
    const auto report = filter_.filter(toRawCloud(scan, params_.max_range_m), cloud);
    if (!report.accepted()) std::fprintf(stderr, "scan %llu rejected: %s\n", static_cast<unsigned long long>(scan.seq),
                                         mapping::toString(report.verdict));
    integrator_.integrate(cloud);
  }
  const octomap::OcTree& tree() const { return tree_; }

 private:
  static mapping::FilterParams filterParams(const sim::World& world, double max_range_m) {
    mapping::FilterParams fp;
    const auto lo = world.bounds.min().cast<float>(), hi = world.bounds.max().cast<float>();
    fp.bounds = {octomap::point3d(lo.x(), lo.y(), lo.z()), octomap::point3d(hi.x(), hi.y(), hi.z())};
    fp.max_range_m = max_range_m;
    return fp;
  }
  mapping::FilterParams params_;
  mapping::CloudFilter filter_;
  octomap::OcTree tree_;
  mapping::Integrator integrator_;
};

/// The simulator's range sensor (default: the paper's lidar) in a world, from lidarPoses(): the
/// mapping core's scan source for benchmarks on real scene geometry.
class SimLidarSource : public mapping::ScanSource {
 public:
  /// Scans on the survey path (lidarPoses: far apart, mostly new space each) or a 10 Hz flight
  /// (flightPoses: overlapping, as the mapping service meets them in a mission).
  enum class Path { kSurvey, kFlight };
  SimLidarSource(const std::string& world_file, size_t scans, Path path = Path::kSurvey,
                 sensor::RangeSensor sensor = {});
  std::string name() const override { return name_; }
  size_t scanCount() const override { return poses_.size(); }
  mapping::RawCloud scan(size_t i) const override;
  mapping::Bounds bounds() const override;
  double maxRangeM() const override { return lidar_.params().sensor.max_range_m; }

 private:
  sim::World world_;
  sim::RayCaster caster_;
  sim::Lidar lidar_;
  std::string name_;
  std::vector<Eigen::Isometry3d> poses_;
};

}  // namespace swap::bench
