#include "planner/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "planner/test_maps.hpp"

namespace swap::planner {
namespace {

using core::Vec3;

// A 10 x 6 x 4 m free room with a wall at x = 5 (0.2 m thick) that has two openings:
// a 0.4 m gap (smaller than the inflated robot) and a 1.4 m gap (larger).
class CollisionTest : public ::testing::Test {
 protected:
  CollisionTest() : tree(0.2) {
    testmaps::fill(tree, Vec3(0, 0, 0), Vec3(10, 6, 4), false);
    testmaps::fill(tree, Vec3(5, 0, 0), Vec3(5.2, 1.0, 4), true);
    testmaps::fill(tree, Vec3(5, 1.4, 0), Vec3(5.2, 3.0, 4), true);  // gap 1.0-1.4: 0.4 m
    testmaps::fill(tree, Vec3(5, 4.4, 0), Vec3(5.2, 6.0, 4), true);  // gap 3.0-4.4: 1.4 m
    bounds = {Vec3(0, 0, 0), Vec3(10, 6, 4)};
  }
  octomap::OcTree tree;
  core::Aabb bounds;
};

TEST_F(CollisionTest, BoxNextToWall) {
  const auto grid = testmaps::gridOf(tree, bounds);
  CollisionChecker checker(grid, CollisionParams{});
  checker.prepare(bounds, Vec3(2, 2, 2));
  EXPECT_TRUE(checker.pointFree(Vec3(4.2, 2.0, 2.0)));   // 0.8 m from the wall face
  EXPECT_FALSE(checker.pointFree(Vec3(4.85, 2.0, 2.0)));  // 0.15 m from it
  EXPECT_FALSE(checker.pointFree(Vec3(5.1, 2.0, 2.0)));   // inside it
  EXPECT_FALSE(checker.pointFree(Vec3(2, 2, 0.1)));       // box below the floor of the bounds
}

// Found by integration.hostile_samples: a plan request from a far-away (finite) start made
// prepare() index past its arrays (casting a huge double to int is undefined).
TEST_F(CollisionTest, FarAwayRobotAndRegionAreHarmless) {
  const auto grid = testmaps::gridOf(tree, bounds);
  for (const double far : {1e12, -1e12, 1e30, -1e300}) {
    const Vec3 robot(far, 2, -far);
    const Vec3 lo = robot.cwiseMin(Vec3(1, 1, 1)), hi = robot.cwiseMax(Vec3(9, 5, 3));
    CollisionChecker checker(grid, CollisionParams{});
    checker.prepare({lo, hi}, robot);
    EXPECT_FALSE(checker.pointFree(robot));
    EXPECT_TRUE(checker.pointFree(Vec3(2, 2, 2)));
    EXPECT_FALSE(checker.segmentFree(Vec3(2, 2, 2), robot));
    EXPECT_FALSE(checker.segmentFree(robot, Vec3(2, 2, 2)));
  }
  const auto i = grid.indexOf(Vec3(std::nan(""), 1e300, -1e300));
  EXPECT_FALSE(grid.inside(i));
}

TEST_F(CollisionTest, GapsSmallerAndLargerThanTheRobot) {
  const auto grid = testmaps::gridOf(tree, bounds);
  CollisionChecker checker(grid, CollisionParams{});
  checker.prepare(bounds, Vec3(2, 2, 2));
  EXPECT_FALSE(checker.segmentFree(Vec3(3, 1.2, 2), Vec3(7, 1.2, 2)));  // 0.4 m gap
  EXPECT_TRUE(checker.segmentFree(Vec3(3, 3.7, 2), Vec3(7, 3.7, 2)));   // 1.4 m gap
  EXPECT_FALSE(checker.segmentFree(Vec3(3, 2.0, 2), Vec3(7, 2.0, 2)));  // through the wall
}

TEST_F(CollisionTest, UnknownIsNotFreeExceptAroundTheRobot) {
  // Forget a block of space: it becomes unknown.
  octomap::OcTree partial(0.2);
  testmaps::fill(partial, Vec3(0, 0, 0), Vec3(4, 6, 4), false);
  const auto grid = testmaps::gridOf(partial, bounds);
  CollisionChecker checker(grid, CollisionParams{});
  checker.prepare(bounds, Vec3(2, 2, 2));
  EXPECT_TRUE(checker.pointFree(Vec3(2, 3, 2)));
  EXPECT_FALSE(checker.pointFree(Vec3(6, 3, 2)));       // unknown
  EXPECT_FALSE(checker.segmentFree(Vec3(2, 3, 2), Vec3(6, 3, 2)));
  // The robot sits in unknown space (it cannot see itself): it may still leave it.
  checker.prepare(bounds, Vec3(4.3, 3, 2));
  EXPECT_TRUE(checker.pointFree(Vec3(4.3, 3, 2)));
  EXPECT_TRUE(checker.segmentFree(Vec3(4.3, 3, 2), Vec3(3, 3, 2)));
}

TEST_F(CollisionTest, ABlockedRobotMayBackAwayButNotGoDeeper) {
  const auto grid = testmaps::gridOf(tree, bounds);
  CollisionChecker checker(grid, CollisionParams{});
  const Vec3 robot(4.75, 2.0, 2.0);  // its inflated box reaches the wall at x = 5
  checker.prepare(bounds, robot);
  ASSERT_FALSE(checker.pointFree(robot));
  EXPECT_TRUE(checker.segmentFree(robot, Vec3(3.5, 2.0, 2.0)));    // away from the wall
  EXPECT_FALSE(checker.segmentFree(robot, Vec3(5.5, 2.0, 2.0)));   // through it
  EXPECT_FALSE(checker.segmentFree(Vec3(4.74, 2.0, 2.0), Vec3(3.5, 2.0, 2.0)));  // only from the robot
  // An edge is flown either way: one that ends at the robot is checked as the one from it.
  EXPECT_TRUE(checker.segmentFree(Vec3(3.5, 2.0, 2.0), robot));
  EXPECT_FALSE(checker.segmentFree(Vec3(5.5, 2.0, 2.0), robot));
  // A planner may start there, but nowhere else that is blocked.
  EXPECT_TRUE(checker.startAllowed(robot));
  EXPECT_FALSE(checker.startAllowed(Vec3(4.74, 2.0, 2.0)));
  // The first blocked sample of a segment that goes deeper is the first past the escape radius
  // (0.3 m of this 1 m segment, sampled every 0.1 m); none before it was checked, so the last
  // free one is the start.
  const auto blocked = checker.firstBlocked(robot, Vec3(5.75, 2.0, 2.0));
  ASSERT_TRUE(blocked.has_value());
  EXPECT_NEAR(blocked->at, 0.4, 0.051);
  EXPECT_EQ(blocked->last_free, 0.0);
  EXPECT_FALSE(checker.firstBlocked(robot, Vec3(3.5, 2.0, 2.0)).has_value());
  // From a free pose toward the wall: the last free sample is the one just before the blocked one.
  const auto toward = checker.firstBlocked(Vec3(3.9, 2.0, 2.0), Vec3(4.9, 2.0, 2.0));  // 1 m
  ASSERT_TRUE(toward.has_value());
  EXPECT_GT(toward->at, toward->last_free);
  EXPECT_LE(toward->at - toward->last_free, 0.1 + 1e-9);  // one sample apart
  EXPECT_TRUE(checker.pointFree(Vec3(3.9 + toward->last_free, 2.0, 2.0)));
  EXPECT_FALSE(checker.pointFree(Vec3(3.9 + toward->at, 2.0, 2.0)));
}

TEST_F(CollisionTest, MaskAndDirectCheckAgreeEverywhere) {
  const auto grid = testmaps::gridOf(tree, bounds);
  CollisionChecker prepared(grid, CollisionParams{}), direct(grid, CollisionParams{});
  prepared.prepare(bounds, Vec3(2, 2, 2));
  direct.prepare({Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1)}, Vec3(2, 2, 2));  // region elsewhere: direct path
  for (double x = 3.5; x < 6.5; x += 0.07)
    for (double y = 0.5; y < 5.5; y += 0.13) {
      const Vec3 p(x, y, 2.0);
      ASSERT_EQ(prepared.pointFree(p), direct.pointFree(p)) << p.transpose();
    }
}

TEST_F(CollisionTest, FclAgreesOnOccupiedSpace) {
  auto shared = std::make_shared<octomap::OcTree>(tree);
  FclValidator fcl(shared, Vec3(0.38, 0.38, 0.24), 0.1);
  EXPECT_TRUE(fcl.boxFree(Vec3(4.2, 2.0, 2.0), 0.0));
  EXPECT_FALSE(fcl.boxFree(Vec3(4.9, 2.0, 2.0), 0.0));
  EXPECT_TRUE(fcl.pathFree({Vec3(3, 3.7, 2), Vec3(7, 3.7, 2)}, 0.1));
  EXPECT_FALSE(fcl.pathFree({Vec3(3, 1.2, 2), Vec3(7, 1.2, 2)}, 0.1));
  // A start touching the obstacle may back away from it, never go on into it.
  EXPECT_TRUE(fcl.pathFree({Vec3(4.9, 2.0, 2.0), Vec3(3.0, 2.0, 2.0)}, 0.1));
  EXPECT_FALSE(fcl.pathFree({Vec3(4.9, 2.0, 2.0), Vec3(7.0, 2.0, 2.0)}, 0.1));
}

TEST(CollisionParams, Validation) {
  CollisionParams p;
  p.robot_size = Vec3(0.38, -1, 0.24);
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace swap::planner
