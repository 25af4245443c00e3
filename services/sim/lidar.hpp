// The simulated range sensor (a lidar or a depth camera, sensor/range_sensor.hpp): one frame's
// rays cast in one instant, then the sensor's imperfections applied (range noise, missing
// returns, mixed pixels at depth edges, segmentation label noise), reproducibly from the seed.
#pragma once

#include <cstdint>
#include <vector>

#include "sensor/range_sensor.hpp"
#include "sim/ray_caster.hpp"

namespace swap::sim {

/// The simulated range sensor: the robot's sensor model (sensor/range_sensor.hpp: pattern,
/// field of view, range, rate and the imperfections of its returns), a seed and a mount.
struct LidarParams {
  sensor::RangeSensor sensor;          ///< default: the paper's 64 x 1024, 360 x 90 deg, 50 m, no noise
  uint64_t seed = 1;                   ///< noise seed; scans are reproducible from (seed, seq)
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();  ///< sensor pose in the body frame

  /// Throws core::ParamError naming the sensor file's key.
  void validate() const;
};

/// One scan in the world frame. Rays without a return within range appear as points at max
/// range with no_return = 1 (so free space can be cleared along them) and semantic id 0. A return
/// the sensor's noise drops (at random, or at a grazing angle) is not in the scan at all, as a
/// real driver's zero-range pixel carries no information.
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

/// The range sensor over a RayCaster.
class Lidar {
 public:
  /// `labels`: the world's semantic ids, those a mislabelled point may be given.
  Lidar(const RayCaster& caster, LidarParams params, std::vector<int32_t> labels = {});

  /// Scans from the vehicle (body) pose; `seq` selects the frame (the rosette's pattern) and the
  /// noise sequence, `threads` 0 = caster default.
  SegmentedScan scan(const Eigen::Isometry3d& body_pose, uint64_t seq = 0, double stamp = 0.0, int threads = 0) const;
  /// Number of rays per frame.
  size_t rayCount() const { return params_.sensor.raysPerFrame(); }
  const LidarParams& params() const { return params_; }
  /// Unit ray directions of frame `seq` in the sensor frame (x forward, z up). Spinning and
  /// pinhole: row-major (row r from the lowest elevation, column k), the same every frame;
  /// rosette: the frame's part of one endless low-discrepancy sequence.
  std::vector<Eigen::Vector3f> directions(uint64_t seq = 0) const;

 private:
  // The sensor's imperfections on a cast frame: missing returns, range noise, mixed pixels and
  // label noise. `ranges` and `incidence_cos` per ray (channel-major; range < 0: no hit).
  void applyNoise(SegmentedScan& out, const std::vector<Eigen::Vector3f>& dirs, const Eigen::Matrix3f& rot,
                  const Eigen::Vector3f& origin, const std::vector<float>& ranges,
                  const std::vector<float>& incidence_cos) const;

  /// One of the world's labels other than `label`, picked by `u` in [0, 1); 0 when there is none.
  int32_t otherLabel(int32_t label, double u) const;

  const RayCaster& caster_;
  LidarParams params_;
  std::vector<int32_t> labels_;
  int rows_ = 1, cols_ = 1;            ///< the ray grid (rosette: one row)
  std::vector<Eigen::Vector3f> grid_;  ///< spinning, pinhole: the fixed directions
  std::vector<uint32_t> trace_order_;  ///< grid indices in the order rays are cast
};

/// Deterministic uniform sample in [0, 1) for (seed, stream, index).
double hashedUniform(uint64_t seed, uint64_t stream, uint64_t index);
/// Deterministic standard normal sample for (seed, stream, index), independent of thread count.
double hashedGaussian(uint64_t seed, uint64_t stream, uint64_t index);

}  // namespace swap::sim
