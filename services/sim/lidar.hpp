// Semantic 3D lidar: a fixed grid of rays (channels x points per revolution) cast in one instant.
#pragma once

#include "sim/ray_caster.hpp"

#include <cstdint>
#include <vector>

namespace swap::sim {

/// Lidar parameters (defaults: paper simulation profile, Ouster-like 64 x 1024).
struct LidarParams {
  double horizontal_fov_deg = 360.0;
  double vertical_fov_deg = 90.0;      ///< symmetric about the sensor's horizontal plane
  int channels = 64;                   ///< rows, evenly spaced over the vertical FOV
  int points_per_revolution = 1024;    ///< columns, evenly spaced over the horizontal FOV
  double max_range_m = 50.0;
  double range_noise_sigma_m = 0.0;    ///< Gaussian range noise on returns
  double rate_hz = 10.0;               ///< scans per second (used by the caller's scheduler)
  uint64_t seed = 1;                   ///< noise seed; scans are reproducible from (seed, seq)
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();  ///< sensor pose in the body frame

  /// Throws core::ParamError (a std::invalid_argument) naming the key in the sim config's `lidar`
  /// section (the seed's range is the file's).
  void validate() const;
};

/// One scan in the world frame. Rays without a return within range appear as points at max
/// range with no_return = 1 (so free space can be cleared along them) and semantic id 0.
struct SegmentedScan {
  uint64_t seq = 0;
  double stamp = 0.0;                         ///< seconds (simulation time)
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();  ///< world frame
  std::vector<Eigen::Vector3f> points;        ///< world frame, metres
  std::vector<int32_t> semantic_ids;          ///< per point, 0 = none
  std::vector<uint8_t> no_return;             ///< per point, 1 = max-range ray without a hit

  size_t size() const { return points.size(); }
  size_t returnCount() const;
};

/// Lidar sensor over a RayCaster.
class Lidar {
 public:
  Lidar(const RayCaster& caster, LidarParams params);

  /// Scans from the vehicle (body) pose; `seq` selects the noise sequence, `threads` 0 = caster default.
  SegmentedScan scan(const Eigen::Isometry3d& body_pose, uint64_t seq = 0, double stamp = 0.0, int threads = 0) const;
  /// Number of rays per scan.
  size_t rayCount() const { return directions_.size(); }
  const LidarParams& params() const { return params_; }
  /// Unit ray directions in the sensor frame, channel-major (row c, column k at c * columns + k).
  const std::vector<Eigen::Vector3f>& directions() const { return directions_; }

 private:
  const RayCaster& caster_;
  LidarParams params_;
  std::vector<Eigen::Vector3f> directions_;
  std::vector<uint32_t> trace_order_;  ///< channel-major indices in the order rays are cast
};

/// Deterministic standard normal sample for (seed, stream, index), independent of thread count.
double hashedGaussian(uint64_t seed, uint64_t stream, uint64_t index);

}  // namespace swap::sim
