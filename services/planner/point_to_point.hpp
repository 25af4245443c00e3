#pragma once
// Point-to-point planning to a distant goal with OMPL (RRT-Connect over the robot's position,
// validity and motions from the CollisionChecker, then OMPL's path simplifier). Used where the
// graphs do not connect: a frontier or home the global graph cannot reach.

#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "planner/collision.hpp"

namespace swap::planner {

struct PointToPointParams {
  double time_budget_s = 0.2;  ///< OMPL solve time
  double range = 2.0;          ///< [m] RRT-Connect extension step
  uint64_t seed = 1;           ///< OMPL's, process-wide: only the first call's counts
  /// Motions checked at most: a goal sealed off from the start grows both trees for the whole
  /// budget, by hundreds of MB a second in open space; a way that exists takes far fewer.
  std::size_t max_motion_checks = 100'000;
};

/// A collision-free polyline from start to goal inside `region`, or nothing within the time budget
/// and the motion checks.
std::optional<std::vector<core::Vec3>> planPointToPoint(const CollisionChecker& checker, const core::Aabb& region,
                                                        const core::Vec3& start, const core::Vec3& goal,
                                                        const PointToPointParams& params = {});

}  // namespace swap::planner
