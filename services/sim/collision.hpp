// Robot box against world triangles: exact separating-axis test with an Embree broad phase.
#pragma once

#include "sim/ray_caster.hpp"

namespace swap::sim {

/// True if triangle (a, b, c) and the box (centre, half extents, orientation) overlap, touching included.
bool triangleBoxOverlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& box_centre, const Eigen::Vector3d& half_extents,
                        const Eigen::Matrix3d& box_rotation = Eigen::Matrix3d::Identity());

/// Collision queries of a yaw-aligned box against the world geometry.
class CollisionChecker {
 public:
  /// `box_size` in metres (x along the body's forward axis); the caster must outlive the checker.
  CollisionChecker(const RayCaster& caster, const Eigen::Vector3d& box_size);

  /// True if the box centred at the pose (rotated by its yaw) touches any triangle or lies inside
  /// a closed object (its centre sees the back of a surface straight above it).
  bool collides(const Pose4& pose) const;
  /// Index of one colliding triangle, or -1.
  int64_t firstCollidingTriangle(const Pose4& pose) const;
  const Eigen::Vector3d& boxSize() const { return box_size_; }

 private:
  const RayCaster& caster_;
  Eigen::Vector3d box_size_;
};

}  // namespace swap::sim
