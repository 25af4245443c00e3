#include "planner/gain.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <set>
#include <tuple>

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

TEST(CountedCells, ABitPerCellOfTheCubeAndAStampPerCellOfTheGridAgree) {
  octomap::OcTree tree(0.2);
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(12, 10, 6)});
  const double range = 2.0;
  const int reach = static_cast<int>(std::ceil(range / grid.resolution())) + 1;
  CountedCells bits(grid, range), stamps(grid, range, 0);  // max 0 local cells: stamps
  std::mt19937 rng(7);
  for (int viewpoint = 0; viewpoint < 20; ++viewpoint) {
    const Index c{int(rng() % grid.sizeX()), int(rng() % grid.sizeY()), int(rng() % grid.sizeZ())};
    bits.reset(c);
    stamps.reset(c);
    std::set<std::tuple<int, int, int>> seen;
    std::uniform_int_distribution<int> offset(-reach, reach);
    for (int k = 0; k < 4000; ++k) {
      // Corners of the cube too: the farthest cells a ray reaches.
      const Index i = k < 8 ? Index{c.x + (k & 1 ? reach : -reach), c.y + (k & 2 ? reach : -reach),
                                    c.z + (k & 4 ? reach : -reach)}
                            : Index{c.x + offset(rng), c.y + offset(rng), c.z + offset(rng)};
      if (!grid.inside(i)) continue;
      const bool first = seen.insert({i.x, i.y, i.z}).second;
      ASSERT_EQ(bits.firstVisit(i, grid.linear(i)), first);
      ASSERT_EQ(stamps.firstVisit(i, grid.linear(i)), first);
    }
  }
}

TEST(CountedCells, NoRayLeavesTheCubeAroundItsOrigin) {
  // What the bit set relies on: traverseRay stops within ceil(range / resolution) + 1 cells.
  octomap::OcTree tree(0.2);
  const auto grid = testmaps::gridOf(tree, {Vec3(0, 0, 0), Vec3(12, 10, 6)});
  const double range = 2.3;
  const int reach = static_cast<int>(std::ceil(range / grid.resolution())) + 1;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1), n(-1, 1);
  int farthest = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 p(1 + 10 * u(rng), 1 + 8 * u(rng), 1 + 4 * u(rng));
    Vec3 d(n(rng), n(rng), n(rng));
    if (k % 7 == 0) d = Vec3(1, 0, 0);  // along an axis, from anywhere in the cell
    if (d.norm() < 1e-3) continue;
    const Index o = grid.indexOf(p);
    castRay(grid, p, d.normalized(), range, [&](const Index& i, Cell) {
      farthest = std::max({farthest, std::abs(i.x - o.x), std::abs(i.y - o.y), std::abs(i.z - o.z)});
      return true;
    });
  }
  EXPECT_LE(farthest, reach);
  EXPECT_GE(farthest, reach - 1);  // the bound is tight
}

}  // namespace
}  // namespace swap::planner
