#pragma once
// Information gain of a viewpoint over the occupancy grid, by casting the sensor's rays.
//
// Volumetric gain (GBPlanner, SWAP's exploration): unknown cells the depth sensor would see.
// Surface gain (GBPlannerMod, paper V-A): "unseen surface" cells the camera would see: unknown
// cells, or occupied cells not yet seen by the camera, in both cases next to a free cell.

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry.hpp"
#include "planner/occupancy_grid.hpp"

namespace swap::planner {

/// A sensor frustum centred on the robot's heading: hfov = 2 pi is all around.
struct Frustum {
  double hfov = 2 * M_PI;    ///< [rad]
  double vfov = M_PI / 2;    ///< [rad], symmetric about `elevation`
  double range = 8.0;        ///< [m] gain is counted up to here
  double elevation = 0;      ///< [rad] the field of view's centre above the horizontal (Livox Mid-360: 22.5 deg)
  /// Sees all around: no yaw to choose.
  bool allAround() const { return hfov >= 2 * M_PI - 1e-9; }
};

enum class GainKind { kVolumetric, kSurface };

struct GainParams {
  Frustum depth_sensor;                              ///< for volumetric gain: the range sensor's
  Frustum camera{M_PI * 2 / 3, M_PI / 2, 7.0};       ///< for surface gain and camera marks
  double ray_step = 4.0 * M_PI / 180;                ///< [rad] angular spacing of the cast rays

  /// Throws core::ParamError naming the config key (in the planner's `gain` section).
  void validate() const;
};

/// Casts a ray through the grid (Amanatides-Woo). `visit(index, cell)` returns false to stop.
template <class Visit>
void castRay(const OccupancyGrid& grid, const core::Vec3& origin, const core::Vec3& direction, double range,
             Visit&& visit);

/// [cells] How far a ray of `range` gets from its origin's cell along any axis: it ends at the
/// first cell boundary beyond `range`, one cell more than range / resolution.
inline int rayReach(double range, double resolution) { return static_cast<int>(std::ceil(range / resolution)) + 1; }

/// The cells one viewpoint has counted already (rays overlap near their origin). Its rays stay
/// within `range` of the viewpoint, so a bit per cell of that cube does: 72 KB for 8 m at 0.2 m,
/// which stays in cache where a stamp per cell of the whole grid (12 MB for the default world)
/// does not. A cube of more than `max_local_cells` falls back to the stamps.
class CountedCells {
 public:
  static constexpr size_t kMaxLocalCells = size_t(1) << 26;  // an 8 MB bit set
  CountedCells(const OccupancyGrid& grid, double range, size_t max_local_cells = kMaxLocalCells);
  /// Forgets every cell counted; the next viewpoint is at `centre`.
  void reset(const Index& centre);
  /// True the first time since reset() that cell `i` (linear index `linear`) is seen.
  bool firstVisit(const Index& i, size_t linear) {
    if (local_) {
      const size_t b = size_t(i.x - lo_.x) + width_ * (size_t(i.y - lo_.y) + width_ * size_t(i.z - lo_.z));
      const uint64_t bit = uint64_t(1) << (b & 63);
      if (bits_[b >> 6] & bit) return false;
      bits_[b >> 6] |= bit;
      return true;
    }
    if (stamps_[linear] == stamp_) return false;
    stamps_[linear] = stamp_;
    return true;
  }

 private:
  int reach_ = 0;  // [cells] how far a ray gets from its origin's cell, per axis
  size_t width_ = 0;
  bool local_ = true;
  Index lo_;
  std::vector<uint64_t> bits_;
  std::vector<uint32_t> stamps_;
  uint32_t stamp_ = 0;
};

/// The rays of one frustum at one yaw, cast once from a fixed point in a cell: their cells as
/// offsets from that cell, merged where rays cross the same cells (the lidar's 1 928 rays of 8 m
/// cross 119 k cells, 103 k once merged), depth first. A viewpoint walks this array: an offset
/// and a read per cell instead of the DDA's arithmetic. Every ray through a node continues in
/// that node's subtree, which ends at `end`, so a ray stopped by an occupied cell or the grid's
/// edge skips all the rays behind it at once.
class RayTree {
 public:
  struct Node {
    int16_t dx, dy, dz;
    uint32_t end;  ///< one past the last node of this node's subtree
  };
  /// Where in its cell a viewpoint's rays start, in cells from the cell's lower corner: near the
  /// centre but off it, so that no ray runs exactly through a cell's edge or corner (which cell
  /// comes next there would be up to rounding).
  static core::Vec3 originInCell() { return {0.5123, 0.4871, 0.5347}; }
  /// Throws std::invalid_argument if range / resolution exceeds what an offset holds.
  RayTree(const std::vector<core::Vec3>& directions, double range, double resolution);
  const std::vector<Node>& nodes() const { return nodes_; }
  int reach() const { return reach_; }  ///< [cells] no offset is larger along any axis

 private:
  std::vector<Node> nodes_;
  int reach_ = 0;
};

/// How gains are counted: on ray trees (the planner's), or by casting every ray on its own from
/// the exact position and yaw (the reference the ray trees are checked and timed against).
enum class GainMethod { kRayTree, kRays };

class GainEvaluator {
 public:
  GainEvaluator(const OccupancyGrid& grid, const GainParams& params, unsigned threads = 2);

  /// Gain of each viewpoint (position + yaw), evaluated in parallel. On ray trees, a viewpoint's
  /// rays start near the centre of its position's cell (RayTree::originInCell) and turn by its
  /// yaw rounded to the ray spacing (an all-round sensor ignores the yaw): within a cell and half
  /// a ray step of kRays, which casts them from the exact pose.
  std::vector<double> evaluate(const std::vector<core::Vec3>& positions, const std::vector<double>& yaws, GainKind kind,
                               GainMethod method = GainMethod::kRayTree);
  double evaluateOne(const core::Vec3& position, double yaw, GainKind kind, GainMethod method = GainMethod::kRayTree);

  /// The yaw a ray tree turns the frustum of `kind` by for a viewpoint at `yaw`.
  double treeYaw(GainKind kind, double yaw) const { return binYaw(kind, yawBin(kind, yaw)); }

  /// Marks occupied cells the camera sees from this pose (for surface gain).
  static void markCameraView(OccupancyGrid& grid, const core::Pose& camera, const Frustum& frustum, double ray_step);

  const GainParams& params() const { return params_; }

 private:
  const Frustum& frustum(GainKind kind) const {
    return kind == GainKind::kVolumetric ? params_.depth_sensor : params_.camera;
  }
  const std::vector<core::Vec3>& rays(GainKind kind) const {
    return kind == GainKind::kVolumetric ? depth_rays_ : camera_rays_;
  }
  int yawBins(GainKind kind) const;
  int yawBin(GainKind kind, double yaw) const;
  double binYaw(GainKind kind, int bin) const { return 2 * M_PI * bin / yawBins(kind); }
  const RayTree& tree(GainKind kind, int bin);  // built on first use
  template <class Cast>
  double count(GainKind kind, CountedCells& counted, Cast&& cast) const;
  double gainByRays(const core::Vec3& p, double yaw, GainKind kind, CountedCells& counted) const;
  double gainByTree(const core::Vec3& p, const RayTree& tree, GainKind kind, CountedCells& counted) const;
  std::vector<core::Vec3> rayDirections(const Frustum& f) const;

  const OccupancyGrid& grid_;
  GainParams params_;
  unsigned threads_;
  std::vector<core::Vec3> depth_rays_, camera_rays_;  // in the robot frame (yaw 0)
  std::vector<std::unique_ptr<const RayTree>> trees_[2];  // per kind, per yaw bin
  std::vector<CountedCells> counted_;                  // per thread
};

/// Where rays from one point start: its cell, computed once for all rays from there.
struct RayOrigin {
  core::Vec3 point;
  Index index;
  size_t linear = 0;
  core::Vec3 cell_lo;  // the cell's lower corner
  bool inside = false;
};

inline RayOrigin rayOrigin(const OccupancyGrid& grid, const core::Vec3& point) {
  RayOrigin o;
  o.point = point;
  o.index = grid.indexOf(point);
  o.inside = grid.inside(o.index);
  if (o.inside) {
    o.linear = grid.linear(o.index);
    o.cell_lo = grid.centre(o.index) - core::Vec3::Constant(0.5 * grid.resolution());
  }
  return o;
}

/// castRay's traversal (Amanatides-Woo) with the cell's linear index kept incrementally:
/// `visit(index, linear, cell)` returns false to stop. The state stays in registers and the axis
/// is chosen without branches (it is as good as random along a ray, so a branch mispredicts
/// about every other cell). `Grid` is an OccupancyGrid, or what RayTree walks its rays in.
template <class Grid, class Visit>
void traverseRay(const Grid& grid, const RayOrigin& start, const core::Vec3& direction, double range, Visit&& visit) {
  if (!start.inside) return;
  const double r = grid.resolution();
  const long stride[3] = {1, long(grid.sizeX()), long(grid.sizeX()) * grid.sizeY()};
  const int limit[3] = {grid.sizeX(), grid.sizeY(), grid.sizeZ()};
  int step[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    const double d = direction[a];
    if (d > 0) {
      step[a] = 1;
      t_max[a] = (start.cell_lo[a] + r - start.point[a]) / d;
      t_delta[a] = r / d;
    } else if (d < 0) {
      step[a] = -1;
      t_max[a] = (start.cell_lo[a] - start.point[a]) / d;
      t_delta[a] = -r / d;
    } else {
      step[a] = 0;
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  const long move[3] = {step[0] * stride[0], step[1] * stride[1], step[2] * stride[2]};
  Index i = start.index;
  size_t linear = start.linear;
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  while (true) {
    const Cell cell = grid.atLinear(linear);
    if (!visit(i, linear, cell)) return;
    // if (tx < ty) axis = tx < tz ? x : z; else axis = ty < tz ? y : z
    const bool x_before_y = tx < ty;
    const bool on_x = x_before_y & (tx < tz);
    const bool on_y = !x_before_y & (ty < tz);
    const bool on_z = !(on_x | on_y);
    const double t = on_x ? tx : on_y ? ty : tz;
    tx += on_x ? t_delta[0] : 0.0;
    ty += on_y ? t_delta[1] : 0.0;
    tz += on_z ? t_delta[2] : 0.0;
    i.x += on_x ? step[0] : 0;
    i.y += on_y ? step[1] : 0;
    i.z += on_z ? step[2] : 0;
    linear += size_t((on_x ? move[0] : 0) + (on_y ? move[1] : 0) + (on_z ? move[2] : 0));
    if (t > range || unsigned(i.x) >= unsigned(limit[0]) || unsigned(i.y) >= unsigned(limit[1]) ||
        unsigned(i.z) >= unsigned(limit[2])) {
      return;
    }
  }
}

template <class Visit>
void castRay(const OccupancyGrid& grid, const core::Vec3& origin, const core::Vec3& direction, double range,
             Visit&& visit) {
  traverseRay(grid, rayOrigin(grid, origin), direction, range,
              [&](const Index& i, size_t, Cell c) { return visit(i, c); });
}

}  // namespace swap::planner
