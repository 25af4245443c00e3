#include "planner/exploration_planner.hpp"

#include <gtest/gtest.h>

#include "planner/test_maps.hpp"

namespace swap::planner {
namespace {

using core::Vec3;

// A request from `position` with no home given (the first position planned from is home).
ExplorationRequest request(const Vec3& position, double yaw, double time_left_s) {
  ExplorationRequest r;
  r.position = position;
  r.yaw = yaw;
  r.time_left_s = time_left_s;
  return r;
}

ExplorationPlanner makePlanner(GainKind kind = GainKind::kVolumetric) {
  ExplorationParams params;
  params.local_half_extent = Vec3(5, 5, 1.5);
  GainParams gain;
  gain.depth_sensor.range = 6;
  return ExplorationPlanner(params, CollisionParams{}, gain, kind);
}

// A corridor 30 x 4 x 4 m, its first 6 m known free, the rest unknown.
struct Corridor {
  Corridor() : tree(0.2) { testmaps::fill(tree, Vec3(0, 0, 0), Vec3(6, 4, 4), false); }
  octomap::OcTree tree;
  core::Aabb bounds{Vec3(0, 0, 0), Vec3(30, 4, 4)};
};

TEST(ExplorationPlanner, HeadsTowardsUnknownSpace) {
  Corridor c;
  const auto grid = testmaps::gridOf(c.tree, c.bounds);
  auto planner = makePlanner();
  const auto result = planner.plan(grid, request(Vec3(1, 2, 2), 0.0, 1e6));
  ASSERT_EQ(result.outcome, PlanOutcome::kFound) << result.reason;
  EXPECT_GT(result.path.points.back().x(), 3.0);
  EXPECT_LE(result.path.length(), 6.0 + 1e-9);
  EXPECT_GT(result.gain, 0);
  EXPECT_EQ(result.path.points.size(), result.path.yaws.size());
  // Every point is collision-free in the map.
  CollisionChecker checker(grid, CollisionParams{});
  checker.prepare(c.bounds, Vec3(1, 2, 2));
  EXPECT_TRUE(checker.pathFree(result.path.points));
  auto shared = std::make_shared<octomap::OcTree>(c.tree);
  FclValidator fcl(shared, Vec3(0.38, 0.38, 0.24), 0.1);
  EXPECT_TRUE(fcl.pathFree(result.path.points, 0.1));
}

TEST(ExplorationPlanner, ATraversedTourJoinsTheGraphAroundIt) {
  // A lawnmower tour over a free 12 x 12 m room, added as traversed: from its end the way home
  // must run through the room, not back along the whole tour.
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 12, 4), false);
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(12, 12, 4)});
  auto planner = makePlanner();
  std::vector<Vec3> tour;
  for (int row = 0; row < 6; ++row)
    for (int k = 0; k <= 10; ++k) tour.emplace_back(row % 2 ? 11 - k : 1 + k, 1 + 2 * row, 2);
  double length = 0;
  for (size_t i = 1; i < tour.size(); ++i) length += (tour[i] - tour[i - 1]).norm();
  planner.addTraversedPath(grid, tour);
  const double straight = (tour.back() - tour.front()).norm();
  const double home = planner.timeToHome(tour.back()) * 1.5;  // homing speed 1.5 m/s
  EXPECT_LT(home, 1.5 * straight) << "tour " << length << " m, straight " << straight << " m";
}

TEST(ExplorationPlanner, ANarrowSensorTurnsWhereItStandsFirst) {
  // Only a 1.2 m cube around the robot is known free, too small for a vertex 0.6 m away (edge_min)
  // with unknown space counted free within 0.5 m: a depth camera (87 deg) turns on the spot to
  // see more; a lidar all around has nothing to turn to.
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(4.4, 4.4, 1.4), Vec3(5.6, 5.6, 2.6), false);
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(10, 10, 4)});
  ExplorationParams params;
  params.local_half_extent = Vec3(5, 5, 1.5);
  GainParams gain;
  gain.depth_sensor = {core::degToRad(87), core::degToRad(58), 6.0, 0.0};
  CollisionParams collision;
  collision.clear_radius = 0.5;
  ExplorationPlanner camera(params, collision, gain, GainKind::kVolumetric);
  const auto turn = camera.plan(grid, request(Vec3(5, 5, 2), 0.3, 1e6));
  ASSERT_EQ(turn.outcome, PlanOutcome::kFound) << turn.reason;
  ASSERT_EQ(turn.path.points.size(), 2u);
  EXPECT_EQ(turn.path.points[0], Vec3(5, 5, 2));
  EXPECT_EQ(turn.path.points[1], Vec3(5, 5, 2));
  EXPECT_DOUBLE_EQ(turn.path.yaws[0], 0.3);
  EXPECT_GE(std::abs(core::wrapAngle(turn.path.yaws[1] - 0.3)), core::degToRad(87) / 4 - 1e-9);
  EXPECT_GT(turn.gain, 0);
  ExplorationPlanner lidar(params, collision, GainParams{}, GainKind::kVolumetric);
  const auto around = lidar.plan(grid, request(Vec3(5, 5, 2), 0.3, 1e6));
  EXPECT_FALSE(around.outcome == PlanOutcome::kFound && around.path.points.size() == 2 &&
               around.path.points[0] == around.path.points[1]);
}

TEST(ExplorationPlanner, NothingLeftMeansNoGain) {
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(8, 4, 4), false);
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(8, 4, 4)});
  auto planner = makePlanner();
  const auto result = planner.plan(grid, request(Vec3(1, 2, 2), 0.0, 1e6));
  EXPECT_EQ(result.outcome, PlanOutcome::kNoGain) << result.reason;
}

TEST(ExplorationPlanner, FrontiersAreKeptAndRevisitedWhenLocalGainRunsOut) {
  // Known corridor 0..12 m, unknown beyond. The robot is first near the unknown end (frontiers are
  // recorded there), then travels back; where nothing unknown is in sensor range any more, the
  // global stage repositions it to a remembered frontier.
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 4, 4), false);
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(30, 4, 4)});
  ExplorationParams params;
  params.local_half_extent = Vec3(1.5, 1.5, 1.0);
  GainParams gain;
  gain.depth_sensor.range = 5.0;
  ExplorationPlanner planner(params, CollisionParams{}, gain, GainKind::kVolumetric);
  const auto near_end = planner.plan(grid, request(Vec3(10, 2, 2), 0.0, 1e6));
  ASSERT_EQ(near_end.outcome, PlanOutcome::kFound) << near_end.reason;
  EXPECT_FALSE(near_end.global);
  ASSERT_GT(planner.frontierCount(), 0);
  planner.plan(grid, request(Vec3(7.5, 2, 2), M_PI, 1e6));
  const auto far = planner.plan(grid, request(Vec3(4, 2, 2), M_PI, 1e6));
  ASSERT_EQ(far.outcome, PlanOutcome::kFound) << far.reason;
  EXPECT_TRUE(far.global);
  EXPECT_GT(far.path.points.back().x(), 8.0);
}

TEST(ExplorationPlanner, ReturnsHomeWhenTheBudgetRequires) {
  Corridor c;
  const auto grid = testmaps::gridOf(c.tree, c.bounds);
  auto planner = makePlanner();
  ASSERT_EQ(planner.plan(grid, request(Vec3(1, 2, 2), 0.0, 1e6)).outcome, PlanOutcome::kFound);
  const auto home = planner.plan(grid, request(Vec3(4, 2, 2), 0.0, 10.0));  // 10 s left < reserve
  EXPECT_TRUE(home.homing);
  ASSERT_EQ(home.outcome, PlanOutcome::kFound) << home.reason;
  EXPECT_LT((home.path.points.back() - Vec3(1, 2, 2)).norm(), 1e-6);
}

TEST(ExplorationPlanner, RobotOutsideBoundsIsReported) {
  Corridor c;
  const auto grid = testmaps::gridOf(c.tree, c.bounds);
  auto planner = makePlanner();
  const auto r = planner.plan(grid, request(Vec3(-5, 2, 2), 0.0, 1e6));
  EXPECT_EQ(r.outcome, PlanOutcome::kNoPath);
  EXPECT_FALSE(r.reason.empty());
}

TEST(ExplorationPlanner, SurfaceGainModeAlsoPlans) {
  Corridor c;
  testmaps::fill(c.tree, Vec3(3, 0, 0), Vec3(3.2, 1.0, 4), true);  // a surface to look at
  const auto grid = testmaps::gridOf(c.tree, c.bounds);
  auto planner = makePlanner(GainKind::kSurface);
  const auto r = planner.plan(grid, request(Vec3(1, 2, 2), 0.0, 1e6));
  EXPECT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
}

}  // namespace
}  // namespace swap::planner
