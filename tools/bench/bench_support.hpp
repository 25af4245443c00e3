#pragma once
// The support library every swap_bench_* builds from (tools/bench): statistics, timing, JSON
// text, the default world's file, and the simulator's lidar as a scan source for the mapping
// core. Benchmarks print one JSON object on stdout and are never CTest tests.

#include <time.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "mapping/cloud_filter.hpp"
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

inline std::string jsonEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o;
}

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

/// The simulator's lidar in a world, from lidarPoses(): the mapping core's scan source for
/// benchmarks on real scene geometry.
class SimLidarSource : public mapping::ScanSource {
 public:
  SimLidarSource(const std::string& world_file, size_t scans);
  std::string name() const override { return name_; }
  size_t scanCount() const override { return poses_.size(); }
  mapping::RawCloud scan(size_t i) const override;
  mapping::Bounds bounds() const override;
  double maxRangeM() const override { return lidar_.params().max_range_m; }

 private:
  sim::World world_;
  sim::RayCaster caster_;
  sim::Lidar lidar_;
  std::string name_;
  std::vector<Eigen::Isometry3d> poses_;
};

}  // namespace swap::bench
