// A stand-in for the simulator's lidar: an analytic plant-like scene (ground plane, boxes,
// vertical cylinders) ray cast by a spinning multi-channel lidar model, behind the ScanSource
// interface the benchmark and tests consume. The simulator's lidar (services/sim) implements the
// same interface later.
#pragma once

#include "mapping/cloud_filter.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace swap::mapping {

/// A sequence of scans over one world.
class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual std::string name() const = 0;
  virtual size_t scanCount() const = 0;
  /// Scan i (0 <= i < scanCount()), in the world frame.
  virtual RawCloud scan(size_t i) const = 0;
  /// The exploration volume of the world.
  virtual Bounds bounds() const = 0;
  /// Sensor max range in metres; no-return points lie beyond it.
  virtual double maxRangeM() const = 0;
};

/// Spinning lidar: `channels` rows evenly over the vertical field of view, `points_per_channel`
/// columns over the horizontal one.
struct LidarModel {
  int channels = 64;
  int points_per_channel = 1024;
  double horizontal_fov_deg = 360.0;
  double vertical_fov_deg = 90.0;  ///< centred on the horizon
  double max_range_m = 50.0;
  double range_noise_m = 0.01;     ///< Gaussian range noise (sigma), seeded per scan
  /// No-return points are placed at this multiple of max range (beyond it, as stock OctoMap expects).
  double no_return_range_factor = 1.5;

  void validate() const;
};

struct SceneBox {
  octomap::point3d min;
  octomap::point3d max;
  int32_t semantic = 0;
};

struct SceneCylinder {  ///< vertical
  float x = 0, y = 0, radius = 1, z_min = 0, z_max = 1;
  int32_t semantic = 0;
};

/// Ground z = ground_z over the volume's footprint, plus boxes and vertical cylinders.
struct AnalyticScene {
  Bounds volume;
  float ground_z = 0.0f;
  std::vector<SceneBox> boxes;
  std::vector<SceneCylinder> cylinders;

  /// Nearest hit along origin + t * dir (dir unit), 0 < t <= max_t; false if none.
  bool raycast(const octomap::point3d& origin, const octomap::point3d& dir, double max_t, double& t,
               int32_t& semantic) const;
  /// True if p lies inside an object or below the ground.
  bool inside(const octomap::point3d& p) const;

  /// A 44 x 28 x 20 m plant-like scene: tanks, buildings, pipe racks, columns (seeded layout).
  static AnalyticScene plantLike(uint32_t seed);
};

/// Scans of an AnalyticScene from poses along a path.
class SyntheticLidarSource : public ScanSource {
 public:
  SyntheticLidarSource(AnalyticScene scene, LidarModel lidar, std::vector<octomap::point3d> poses,
                       uint32_t seed = 1);
  /// plantLike(seed) scanned from `num_poses` poses along a path through the volume (free space).
  static std::unique_ptr<SyntheticLidarSource> plantPath(size_t num_poses, uint32_t seed = 1,
                                                         LidarModel lidar = {});

  std::string name() const override { return "synthetic_plant"; }
  size_t scanCount() const override { return poses_.size(); }
  RawCloud scan(size_t i) const override;
  Bounds bounds() const override { return scene_.volume; }
  double maxRangeM() const override { return lidar_.max_range_m; }
  const AnalyticScene& scene() const { return scene_; }
  const std::vector<octomap::point3d>& poses() const { return poses_; }

 private:
  AnalyticScene scene_;
  LidarModel lidar_;
  std::vector<octomap::point3d> poses_;
  uint32_t seed_;
};

}  // namespace swap::mapping
