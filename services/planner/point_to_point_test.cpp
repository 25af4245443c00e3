#include "planner/point_to_point.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "planner/test_maps.hpp"

namespace swap::planner {
namespace {

using core::Vec3;

// A 12 x 8 x 4 m room with a wall across it at x = 6 from y = 0 to `wall_end` (8: closed; less
// leaves a door at that side).
struct Room {
  explicit Room(double wall_end) : tree(0.2) {
    testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 8, 4), false);
    testmaps::fill(tree, Vec3(6, 0, 0), Vec3(6.2, wall_end, 4), true);
    grid = std::make_unique<OccupancyGrid>(testmaps::gridOf(tree, bounds));
  }
  octomap::OcTree tree;
  core::Aabb bounds{Vec3(0, 0, 0), Vec3(12, 8, 4)};
  std::unique_ptr<OccupancyGrid> grid;
};

// Plans from `start` (the robot) to `goal` with a second of OMPL time.
std::optional<std::vector<Vec3>> plan(const Room& room, const CollisionChecker& checker, const Vec3& start,
                                      const Vec3& goal, double budget_s = 1.0) {
  PointToPointParams params;
  params.time_budget_s = budget_s;
  return planPointToPoint(checker, room.bounds, start, goal, params);
}

TEST(PointToPoint, FindsAWayAroundAWallWithOmpl) {
  const Room room(6.4);
  CollisionChecker checker(*room.grid, CollisionParams{});
  const Vec3 start(2, 2, 2), goal(10, 2, 2);
  checker.prepare(room.bounds, start);
  ASSERT_FALSE(checker.segmentFree(start, goal));
  const auto path = plan(room, checker, start, goal);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->front(), start);
  EXPECT_LT((path->back() - goal).norm(), 1e-6);
  EXPECT_TRUE(checker.pathFree(*path));
  bool through_door = false;
  for (const auto& p : *path) through_door = through_door || p.y() > 6.4;
  EXPECT_TRUE(through_door);
}

// Found by a default-world mission (seed 1): the map grew around a hovering robot until its own
// box looked blocked, OMPL skipped the start as invalid, and no plan could leave from there.
TEST(PointToPoint, ABlockedRobotBacksAwayAndFindsItsWay) {
  const Room room(6.4);
  CollisionChecker checker(*room.grid, CollisionParams{});
  const Vec3 start(5.75, 2, 2), goal(10, 2, 2);  // the inflated box reaches into the wall
  checker.prepare(room.bounds, start);
  ASSERT_FALSE(checker.pointFree(start));
  const auto path = plan(room, checker, start, goal);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->front(), start);
  EXPECT_LT((path->back() - goal).norm(), 1e-6);
  EXPECT_TRUE(checker.pathFree(*path));
  for (size_t i = 1; i < path->size(); ++i) EXPECT_TRUE(checker.pointFree((*path)[i])) << i;
}

TEST(PointToPoint, NoWayThroughAClosedWall) {
  const Room room(8.0);
  CollisionChecker checker(*room.grid, CollisionParams{});
  checker.prepare(room.bounds, Vec3(2, 2, 2));
  EXPECT_FALSE(plan(room, checker, Vec3(2, 2, 2), Vec3(10, 2, 2), 0.2).has_value());
}

// Found by hostile plan requests: a goal sealed off made RRT-Connect grow its trees for the whole
// budget, and the planner's memory by 300 MB. The motion checks end the search long before.
TEST(PointToPoint, ASealedOffGoalEndsAtTheMotionChecksBeforeTheBudget) {
  const Room room(8.0);
  CollisionChecker checker(*room.grid, CollisionParams{});
  checker.prepare(room.bounds, Vec3(2, 2, 2));
  PointToPointParams params;
  params.time_budget_s = 30.0;
  params.max_motion_checks = 20'000;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(planPointToPoint(checker, room.bounds, Vec3(2, 2, 2), Vec3(10, 2, 2), params).has_value());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

}  // namespace
}  // namespace swap::planner
