#pragma once
// Information gain of a viewpoint over the occupancy grid, by casting the sensor's rays.
//
// Volumetric gain (GBPlanner, SWAP's exploration): unknown cells the depth sensor would see.
// Surface gain (GBPlannerMod, paper V-A): "unseen surface" cells the camera would see: unknown
// cells, or occupied cells not yet seen by the camera, in both cases next to a free cell.

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "planner/occupancy_grid.hpp"

namespace swap::planner {

/// A sensor frustum centred on the robot's heading: hfov = 2 pi is all around.
struct Frustum {
  double hfov = 2 * M_PI;    ///< [rad]
  double vfov = M_PI / 2;    ///< [rad], symmetric about the horizontal
  double range = 8.0;        ///< [m] gain is counted up to here
};

enum class GainKind { kVolumetric, kSurface };

struct GainParams {
  Frustum depth_sensor;                              ///< for volumetric gain
  Frustum camera{M_PI * 2 / 3, M_PI / 2, 7.0};       ///< for surface gain and camera marks
  double ray_step = 4.0 * M_PI / 180;                ///< [rad] angular spacing of the cast rays

  void validate() const;
};

/// Casts a ray through the grid (Amanatides-Woo). `visit(index, cell)` returns false to stop.
template <class Visit>
void castRay(const OccupancyGrid& grid, const core::Vec3& origin, const core::Vec3& direction, double range,
             Visit&& visit);

class GainEvaluator {
 public:
  GainEvaluator(const OccupancyGrid& grid, const GainParams& params, unsigned threads = 2);

  /// Gain of each viewpoint (position + yaw), evaluated in parallel.
  std::vector<double> evaluate(const std::vector<core::Vec3>& positions, const std::vector<double>& yaws,
                               GainKind kind);
  double evaluateOne(const core::Vec3& position, double yaw, GainKind kind);

  /// Marks occupied cells the camera sees from this pose (for surface gain).
  static void markCameraView(OccupancyGrid& grid, const core::Pose& camera, const Frustum& frustum, double ray_step);

  const GainParams& params() const { return params_; }

 private:
  double gainAt(const core::Vec3& p, double yaw, GainKind kind, std::vector<uint32_t>& stamps, uint32_t stamp) const;
  std::vector<core::Vec3> rayDirections(const Frustum& f) const;

  const OccupancyGrid& grid_;
  GainParams params_;
  unsigned threads_;
  std::vector<core::Vec3> depth_rays_, camera_rays_;  // in the robot frame (yaw 0)
  std::vector<std::vector<uint32_t>> stamps_;          // per thread: last viewpoint that counted a cell
  std::vector<uint32_t> next_stamp_;
};

template <class Visit>
void castRay(const OccupancyGrid& grid, const core::Vec3& origin, const core::Vec3& direction, double range,
             Visit&& visit) {
  const double r = grid.resolution();
  Index i = grid.indexOf(origin);
  int step[3];
  double t_max[3], t_delta[3];
  const core::Vec3 cell_lo = grid.centre(i) - core::Vec3::Constant(0.5 * r);
  for (int a = 0; a < 3; ++a) {
    const double d = direction[a];
    if (d > 0) {
      step[a] = 1;
      t_max[a] = (cell_lo[a] + r - origin[a]) / d;
      t_delta[a] = r / d;
    } else if (d < 0) {
      step[a] = -1;
      t_max[a] = (cell_lo[a] - origin[a]) / d;
      t_delta[a] = -r / d;
    } else {
      step[a] = 0;
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  double t = 0;
  while (t <= range && grid.inside(i)) {
    if (!visit(i, grid.at(i))) return;
    const int a = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    t = t_max[a];
    t_max[a] += t_delta[a];
    (a == 0 ? i.x : a == 1 ? i.y : i.z) += step[a];
  }
}

}  // namespace swap::planner
