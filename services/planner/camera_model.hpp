#pragma once
// The inspection camera as the planners see it: frustum, l_max, theta_I_max, occlusion by the map.

#include <algorithm>
#include <cmath>

#include "core/geometry.hpp"
#include "planner/gain.hpp"
#include "planner/occupancy_grid.hpp"

namespace swap::planner {

struct InspectionCamera {
  double hfov = 2 * M_PI / 3;          ///< [rad]
  double vfov = M_PI / 2;              ///< [rad]
  double l_max = 0.93;                 ///< [m] farthest distance with r_min
  double theta_max = M_PI / 4;         ///< [rad] max angle between view ray and outward normal
  double min_pitch = 0.0;              ///< [rad] gimbal range (camera elevation, > 0 looks up);
  double max_pitch = 0.0;              ///< [rad] min = max = 0: a fixed, level camera (paper)

  /// l_max from a minimum resolution [px/cm^2] for an image of w x h pixels.
  static double lMaxFor(double r_min_px_per_cm2, double width_px, double height_px, double hfov, double vfov) {
    return std::sqrt(width_px * height_px / (4.0 * std::tan(hfov / 2) * std::tan(vfov / 2) * 1e4 * r_min_px_per_cm2));
  }

  double clampPitch(double pitch) const { return std::clamp(pitch, min_pitch, max_pitch); }

  /// True if a face with centroid c and outward normal n is inspected from (p, yaw, pitch),
  /// ignoring occlusion. Returns the distance via `d`.
  bool sees(const core::Vec3& p, double yaw, double pitch, const core::Vec3& c, const core::Vec3& n,
            double* distance = nullptr) const {
    const core::Vec3 to_face = c - p;
    const double d = to_face.norm();
    if (d > l_max || d < 1e-6) return false;
    if (-to_face.dot(n) / d <= std::cos(theta_max)) return false;  // from (c -> p) vs n
    const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
    const double h = cy * to_face.x() + sy * to_face.y();   // horizontal forward
    const double y = -sy * to_face.x() + cy * to_face.y();  // left
    const double x = cp * h + sp * to_face.z();             // optical axis
    const double z = -sp * h + cp * to_face.z();            // image up
    if (x <= 0) return false;
    if (std::abs(y) > x * std::tan(hfov / 2) || std::abs(z) > x * std::tan(vfov / 2)) return false;
    if (distance) *distance = d;
    return true;
  }
};

/// True if an occupied cell lies between p and c, ignoring the cells within `end_margin` of c
/// (the surface itself is mapped as occupied there).
inline bool occluded(const OccupancyGrid& grid, const core::Vec3& p, const core::Vec3& c, double end_margin) {
  const core::Vec3 d = c - p;
  const double length = d.norm() - end_margin;
  if (length <= 0) return false;
  bool blocked = false;
  castRay(grid, p, d.normalized(), length, [&](const Index&, Cell cell) {
    if (cell == Cell::kOccupied) {
      blocked = true;
      return false;
    }
    return true;
  });
  return blocked;
}

}  // namespace swap::planner
