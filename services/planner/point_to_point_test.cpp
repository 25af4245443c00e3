#include "planner/point_to_point.hpp"

#include <gtest/gtest.h>

#include "planner/test_maps.hpp"

namespace swap::planner {
namespace {

using core::Vec3;

TEST(PointToPoint, FindsAWayAroundAWallWithOmpl) {
  // A wall across the room with a single door near one side.
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 8, 4), false);
  testmaps::fill(tree, Vec3(6, 0, 0), Vec3(6.2, 6.4, 4), true);
  const core::Aabb bounds{Vec3(0, 0, 0), Vec3(12, 8, 4)};
  const auto grid = testmaps::gridOf(tree, bounds);
  CollisionChecker checker(grid, CollisionParams{});
  checker.prepare(bounds, Vec3(2, 2, 2));
  const Vec3 start(2, 2, 2), goal(10, 2, 2);
  ASSERT_FALSE(checker.segmentFree(start, goal));
  PointToPointParams params;
  params.time_budget_s = 1.0;
  const auto path = planPointToPoint(checker, bounds, start, goal, params);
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
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 8, 4), false);
  testmaps::fill(tree, Vec3(6, 0, 0), Vec3(6.2, 6.4, 4), true);
  const core::Aabb bounds{Vec3(0, 0, 0), Vec3(12, 8, 4)};
  const auto grid = testmaps::gridOf(tree, bounds);
  CollisionChecker checker(grid, CollisionParams{});
  const Vec3 start(5.75, 2, 2), goal(10, 2, 2);  // the inflated box reaches into the wall
  checker.prepare(bounds, start);
  ASSERT_FALSE(checker.pointFree(start));
  PointToPointParams params;
  params.time_budget_s = 1.0;
  const auto path = planPointToPoint(checker, bounds, start, goal, params);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->front(), start);
  EXPECT_LT((path->back() - goal).norm(), 1e-6);
  EXPECT_TRUE(checker.pathFree(*path));
  for (size_t i = 1; i < path->size(); ++i) EXPECT_TRUE(checker.pointFree((*path)[i])) << i;
}

TEST(PointToPoint, NoWayThroughAClosedWall) {
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 8, 4), false);
  testmaps::fill(tree, Vec3(6, 0, 0), Vec3(6.2, 8, 4), true);
  const core::Aabb bounds{Vec3(0, 0, 0), Vec3(12, 8, 4)};
  const auto grid = testmaps::gridOf(tree, bounds);
  CollisionChecker checker(grid, CollisionParams{});
  checker.prepare(bounds, Vec3(2, 2, 2));
  PointToPointParams params;
  params.time_budget_s = 0.2;
  EXPECT_FALSE(planPointToPoint(checker, bounds, Vec3(2, 2, 2), Vec3(10, 2, 2), params).has_value());
}

}  // namespace
}  // namespace swap::planner
