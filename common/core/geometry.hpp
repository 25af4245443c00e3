#pragma once
// Shared geometry types. Eigen does the maths; these names keep signatures readable.

#include <Eigen/Geometry>

#include <cmath>

namespace swap::core {

using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Quat = Eigen::Quaterniond;

/// A rigid pose in the world frame.
struct Pose {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();

  static Pose fromXYZYaw(double x, double y, double z, double yaw) {
    return {Vec3(x, y, z), Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()))};
  }
  double yaw() const {
    const Vec3 fwd = orientation * Vec3::UnitX();
    return std::atan2(fwd.y(), fwd.x());
  }
  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = orientation.toRotationMatrix();
    t.translation() = position;
    return t;
  }
};

/// Axis-aligned box.
struct Aabb {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();

  bool contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Vec3 size() const { return max - min; }
  double volume() const { return size().prod(); }
  bool valid() const { return (max.array() > min.array()).all() && min.allFinite() && max.allFinite(); }
};

/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}

constexpr double degToRad(double d) { return d * M_PI / 180.0; }
constexpr double radToDeg(double r) { return r * 180.0 / M_PI; }

}  // namespace swap::core
