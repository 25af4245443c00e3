#include "sim/collision.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace swap::sim {
namespace {

// Projections of the triangle and the box on `axis` are disjoint.
bool separated(const Eigen::Vector3d& axis, const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
               const Eigen::Vector3d& v2, const Eigen::Vector3d& h) {
  if (axis.squaredNorm() < 1e-18) return false;  // parallel edges give no axis
  const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const double r = h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

}  // namespace

bool triangleBoxOverlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& box_centre, const Eigen::Vector3d& half_extents,
                        const Eigen::Matrix3d& box_rotation) {
  // Work in the box frame, where the box is axis aligned at the origin.
  const Eigen::Matrix3d rt = box_rotation.transpose();
  const Eigen::Vector3d v0 = rt * (a - box_centre), v1 = rt * (b - box_centre), v2 = rt * (c - box_centre);
  const Eigen::Vector3d& h = half_extents;
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0[k], v1[k], v2[k]}) > h[k] || std::max({v0[k], v1[k], v2[k]}) < -h[k]) return false;
  }
  const Eigen::Vector3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
  if (separated(e[0].cross(e[1]), v0, v1, v2, h)) return false;
  for (const auto& edge : e)
    for (int k = 0; k < 3; ++k)
      if (separated(Eigen::Vector3d::Unit(k).cross(edge), v0, v1, v2, h)) return false;
  return true;
}

CollisionChecker::CollisionChecker(const RayCaster& caster, const Eigen::Vector3d& box_size)
    : caster_(caster), box_size_(box_size) {
  if (!box_size.allFinite() || !(box_size.minCoeff() > 0.0))
    throw std::invalid_argument("CollisionChecker: box size must be > 0 and finite");
}

int64_t CollisionChecker::firstCollidingTriangle(const Pose4& pose) const {
  const Eigen::Vector3d centre = pose.position();
  if (!centre.allFinite() || !std::isfinite(pose.yaw)) throw std::invalid_argument("CollisionChecker: pose is not finite");
  const Eigen::Vector3d half = box_size_ / 2.0;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const TriangleSoup& soup = caster_.soup();
  int64_t found = -1;
  caster_.forEachTriangleNear(centre, half.norm(), [&](uint32_t t) {
    if (triangleBoxOverlap(soup.corner(t, 0), soup.corner(t, 1), soup.corner(t, 2), centre, half, rot)) {
      found = t;
      return false;
    }
    return true;
  });
  if (found >= 0) return found;
  // A box wholly inside a solid touches no triangle: look up from the centre; the first surface
  // hit from its back side means the centre is enclosed.
  const RayHit up = caster_.cast({centre.cast<float>(), Eigen::Vector3f::UnitZ(), std::numeric_limits<float>::infinity()});
  if (up.hit && up.normal.z() > 0.0f) return up.triangle;
  return -1;
}

bool CollisionChecker::collides(const Pose4& pose) const { return firstCollidingTriangle(pose) >= 0; }

}  // namespace swap::sim
