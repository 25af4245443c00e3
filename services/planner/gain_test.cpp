#include "planner/gain.hpp"

#include <gtest/gtest.h>

#include "planner/test_maps.hpp"

namespace swap::planner {
namespace {

using core::Vec3;

TEST(Gain, UnknownSpaceGivesGainKnownSpaceNone) {
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(4, 4, 4), false);
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(12, 4, 4)});
  GainParams params;
  params.depth_sensor.range = 6.0;
  GainEvaluator gain(grid, params, 1);
  const double near_unknown = gain.evaluateOne(Vec3(3.5, 2, 2), 0, GainKind::kVolumetric);
  const double deep_inside = gain.evaluateOne(Vec3(0.5, 2, 2), 0, GainKind::kVolumetric);
  EXPECT_GT(near_unknown, 50);
  EXPECT_LT(deep_inside, near_unknown);
  // Fully known map: nothing to gain.
  octomap::OcTree full(0.2);
  testmaps::fill(full, Vec3(0, 0, 0), Vec3(12, 4, 4), false);
  const auto known = testmaps::gridOf(full, {Vec3(0, 0, 0), Vec3(12, 4, 4)});
  GainEvaluator none(known, params, 1);
  EXPECT_EQ(none.evaluateOne(Vec3(3.5, 2, 2), 0, GainKind::kVolumetric), 0);
}

TEST(Gain, WallBlocksTheView) {
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(4, 4, 4), false);
  testmaps::fill(tree, Vec3(4, 0, 0), Vec3(4.2, 4, 4), true);  // wall closing the room
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(12, 4, 4)});
  GainParams params;
  params.depth_sensor.range = 6.0;
  GainEvaluator gain(grid, params, 1);
  EXPECT_EQ(gain.evaluateOne(Vec3(3.5, 2, 2), 0, GainKind::kVolumetric), 0);
}

TEST(Gain, ParallelEqualsSerial) {
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(4, 4, 4), false);
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(12, 6, 4)});
  GainParams params;
  GainEvaluator one(grid, params, 1), two(grid, params, 2);
  std::vector<Vec3> points;
  std::vector<double> yaws;
  for (int i = 0; i < 9; ++i) {
    points.emplace_back(0.4 + 0.4 * i, 2, 2);
    yaws.push_back(0.3 * i);
  }
  EXPECT_EQ(one.evaluate(points, yaws, GainKind::kVolumetric), two.evaluate(points, yaws, GainKind::kVolumetric));
}

TEST(Gain, SurfaceGainCountsUnseenSurfaceUntilTheCameraSawIt) {
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(6, 6, 4), false);
  testmaps::fill(tree, Vec3(4, 2, 1), Vec3(4.2, 4, 3), true);  // a plate in the room
  auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(6, 6, 4)});
  GainParams params;
  GainEvaluator gain(grid, params, 1);
  const Vec3 viewpoint(2.5, 3, 2);
  const double before = gain.evaluateOne(viewpoint, 0, GainKind::kSurface);
  EXPECT_GT(before, 20);
  EXPECT_EQ(gain.evaluateOne(viewpoint, M_PI, GainKind::kSurface), 0);  // looking away
  GainEvaluator::markCameraView(grid, core::Pose::fromXYZYaw(2.5, 3, 2, 0), params.camera, params.ray_step / 2);
  EXPECT_LT(gain.evaluateOne(viewpoint, 0, GainKind::kSurface), 0.1 * before);
}

}  // namespace
}  // namespace swap::planner
