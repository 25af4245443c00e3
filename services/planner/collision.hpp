#pragma once
// Collision checking of the robot box against the map. Unknown space is not free for flight.
//
// Two layers: a fast, conservative grid check used inside the planners (the robot box inflated by
// a margin and widened to its yaw-independent footprint, against occupied *and* unknown cells,
// precomputed as a dilated mask over the planning region), and an exact FCL check of the box
// against the OctoMap (fcl::OcTree) used to verify the final path before it is flown.

#include <octomap/OcTree.h>

#include <memory>
#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "planner/occupancy_grid.hpp"

namespace swap::planner {

struct CollisionParams {
  core::Vec3 robot_size{0.38, 0.38, 0.24};  ///< [m] robot box (x, y, z)
  double margin = 0.1;                      ///< [m] added on every side
  double step = 0.1;                        ///< [m] sampling step along straight edges
  /// [m] unknown cells within this distance of the robot's current position count as free:
  /// the robot occupies that space, but the lidar cannot see right around (or below) itself.
  double clear_radius = 0.8;

  /// Throws core::ParamError naming the config key in full: these come from two sections of the
  /// planner's config (`robot.size`, `robot.margin`, `collision.step`, `collision.clear_radius`).
  void validate() const;
};

class CollisionChecker {
 public:
  CollisionChecker(const OccupancyGrid& grid, const CollisionParams& params);

  /// Precomputes the blocked mask for `region` (queries inside it cost one lookup per sample).
  /// `robot` is the current position, around which unknown space counts as free.
  void prepare(const core::Aabb& region, const core::Vec3& robot);

  /// True if the inflated robot box at `p` overlaps no occupied or unknown cell and lies in bounds.
  bool pointFree(const core::Vec3& p) const;
  /// pointFree, or the robot's own pose when it is blocked: a planner's start state may be where
  /// the robot stands even when the map has grown around it, so that it can leave.
  bool startAllowed(const core::Vec3& p) const;
  /// True if every sample along the segment is free. Either end may be a blocked robot's pose:
  /// samples within the escape radius of it are then skipped (an edge is flown either way).
  bool segmentFree(const core::Vec3& a, const core::Vec3& b) const;
  /// Shares of a segment's length (0..1): its first blocked sample, and the last sample before it
  /// that was checked free (0, the start, when there is none).
  struct Blocked {
    double at = 0.0;
    double last_free = 0.0;
  };
  /// The first blocked sample of a->b, if any, by the same rules as segmentFree; a segment
  /// longer than any map (or not finite) is blocked at 0.
  std::optional<Blocked> firstBlocked(const core::Vec3& a, const core::Vec3& b) const;
  /// True if every segment of the polyline is free.
  bool pathFree(const std::vector<core::Vec3>& path) const;

  const CollisionParams& params() const { return params_; }
  /// Half extents of the inflated, yaw-independent box [m].
  core::Vec3 inflatedHalfExtent() const { return half_; }

 private:
  bool pointFreeDirect(const core::Vec3& p) const;
  bool isBlockedRobot(const core::Vec3& p) const { return robot_blocked_ && (p - robot_).norm() < 1e-9; }
  bool blockedCell(const Index& i) const;

  const OccupancyGrid& grid_;
  CollisionParams params_;
  core::Vec3 half_;
  Index radius_;  // inflation in cells
  core::Vec3 robot_{core::Vec3::Constant(1e300)};
  // The map can grow around a hovering robot until its own inflated box looks blocked (a scan
  // from close by adds surface voxels); then segments from or to the robot may pass the first
  // `escape_radius` metres so the robot can back away instead of being stuck for good.
  bool robot_blocked_ = false;
  double escape_radius_ = 0.0;
  // Dilated mask over the prepared region: 1 = the robot centred in this cell would collide.
  Index region_lo_{}, region_size_{};
  std::vector<uint8_t> mask_;
};

/// Exact check of the robot box (yawed along the path) against an OctoMap with FCL; occupied
/// voxels only (FCL ignores unknown space, which the grid check already forbids).
class FclValidator {
 public:
  FclValidator(std::shared_ptr<const octomap::OcTree> tree, const core::Vec3& robot_size, double margin);
  ~FclValidator();
  bool boxFree(const core::Vec3& p, double yaw) const;
  /// Samples every `step` along the path (yaw along each segment); true if all free. A start in
  /// collision may escape: samples within margin + one voxel of it are then skipped.
  bool pathFree(const std::vector<core::Vec3>& path, double step) const;
  /// The first sample of the path in collision, if any (same rules as pathFree).
  std::optional<core::Vec3> firstCollision(const std::vector<core::Vec3>& path, double step) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swap::planner
