#include "planner/gain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <set>
#include <tuple>

#include "core/params.hpp"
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

/// A grid of random cells: mostly free, some occupied (a few of them seen by the camera), some
/// unknown, so that rays stop at different depths and both gains count.
OccupancyGrid randomGrid(const core::Aabb& bounds, unsigned seed) {
  OccupancyGrid grid(bounds, 0.2);
  octomap::OcTree keys(0.2);
  std::mt19937 rng(seed);
  for (int z = 0; z < grid.sizeZ(); ++z)
    for (int y = 0; y < grid.sizeY(); ++y)
      for (int x = 0; x < grid.sizeX(); ++x) {
        const Index i{x, y, z};
        const unsigned u = rng() % 100;
        const Cell c = u < 3 ? Cell::kOccupied : u < 80 ? Cell::kFree : Cell::kUnknown;
        grid.set(keys.coordToKey(octomap::point3d(grid.centre(i).x(), grid.centre(i).y(), grid.centre(i).z())), c);
        if (c == Cell::kOccupied && rng() % 3 == 0) grid.markSeenByCamera(i);
      }
  return grid;
}

TEST(RayTree, CountsWhatEveryRayCastOnItsOwnFromItsOriginInTheCellCounts) {
  const auto grid = randomGrid({Vec3(0, 0, 0), Vec3(9, 7, 5)}, 3);
  GainParams params;
  params.depth_sensor.range = 4.0;  // reaches past every face of the grid from some viewpoints
  params.camera.range = 3.5;
  GainEvaluator gain(grid, params, 2);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (const GainKind kind : {GainKind::kVolumetric, GainKind::kSurface}) {
    std::vector<Vec3> origins;
    std::vector<double> yaws, tree_yaws;
    const Vec3 in_cell = (RayTree::originInCell() - Vec3::Constant(0.5)) * grid.resolution();
    for (int k = 0; k < 40; ++k) {
      // Near the faces and corners too, where the tree's nodes leave the grid.
      const Index i{int(rng() % grid.sizeX()), int(rng() % grid.sizeY()), int(rng() % grid.sizeZ())};
      origins.push_back(grid.centre(i) + in_cell);
      yaws.push_back(2 * M_PI * (u(rng) - 0.5) * 3);  // any yaw, several turns either way
      tree_yaws.push_back(gain.treeYaw(kind, yaws.back()));
    }
    const auto by_tree = gain.evaluate(origins, yaws, kind);
    const auto by_rays = gain.evaluate(origins, tree_yaws, kind, GainMethod::kRays);
    ASSERT_EQ(by_tree, by_rays) << (kind == GainKind::kVolumetric ? "volumetric" : "surface");
    EXPECT_GT(*std::max_element(by_tree.begin(), by_tree.end()), 10);
    // Anywhere in the cell is the same.
    std::vector<Vec3> elsewhere;
    for (const auto& o : origins) elsewhere.push_back(o - in_cell + Vec3(0.09 * (u(rng) - 0.5), 0.09, -0.09 * u(rng)));
    EXPECT_EQ(gain.evaluate(elsewhere, yaws, kind), by_tree);
  }
}

TEST(RayTree, NodesAreTheRaysCellsDepthFirstAndSharedNearTheOrigin) {
  octomap::OcTree empty(0.2);
  const auto grid = testmaps::gridOf(empty, {Vec3(0, 0, 0), Vec3(8, 8, 8)});
  std::vector<Vec3> directions;
  for (int k = 0; k < 200; ++k) directions.push_back(Vec3(1, 0.002 * k, 0.001 * k).normalized());  // a thin fan
  const RayTree tree(directions, 3.0, 0.2);
  const auto& nodes = tree.nodes();
  ASSERT_FALSE(nodes.empty());
  EXPECT_EQ(nodes[0].dx, 0);
  EXPECT_EQ(nodes[0].end, nodes.size());  // the origin's cell: every ray starts there
  const RayOrigin o = rayOrigin(grid, grid.centre(grid.indexOf(Vec3(1.1, 1.1, 1.1))));
  size_t cells = 0;
  for (const auto& d : directions)
    traverseRay(grid, o, d, 3.0, [&](const Index&, size_t, Cell) { return ++cells, true; });
  EXPECT_LT(nodes.size(), cells / 5);  // the fan's rays share most of their cells
  for (size_t n = 0; n < nodes.size(); ++n) {
    ASSERT_GT(nodes[n].end, n);
    ASSERT_LE(nodes[n].end, nodes.size());
    // A child is one step from its parent (the node before it, or an ancestor's later child).
    for (size_t c = n + 1; c < nodes[n].end; c = nodes[c].end) {
      ASSERT_LE(std::abs(nodes[c].dx - nodes[n].dx) + std::abs(nodes[c].dy - nodes[n].dy) +
                    std::abs(nodes[c].dz - nodes[n].dz),
                1);
      ASSERT_LE(nodes[c].end, nodes[n].end);
    }
  }
  EXPECT_THROW(RayTree(directions, 1e4, 0.2), std::invalid_argument);
}

TEST(RayTree, YawIsRoundedToTheRaySpacingAndIgnoredAllAround) {
  octomap::OcTree empty(0.2);
  const auto grid = testmaps::gridOf(empty, {Vec3(0, 0, 0), Vec3(4, 4, 4)});
  GainParams params;
  params.ray_step = 2 * M_PI / 90;
  GainEvaluator gain(grid, params, 1);
  EXPECT_EQ(gain.treeYaw(GainKind::kVolumetric, 1.234), 0);  // 360 deg lidar
  EXPECT_NEAR(gain.treeYaw(GainKind::kSurface, 1.234), 2 * M_PI * std::round(1.234 / params.ray_step) / 90, 1e-12);
  EXPECT_NEAR(gain.treeYaw(GainKind::kSurface, -params.ray_step * 1.2), 2 * M_PI - params.ray_step, 1e-12);
  EXPECT_EQ(gain.treeYaw(GainKind::kSurface, 2 * M_PI - 1e-6), 0);
  EXPECT_EQ(gain.treeYaw(GainKind::kSurface, NAN), 0);
  EXPECT_THROW(gain.evaluate({Vec3(1, 1, 1)}, {}, GainKind::kSurface), std::invalid_argument);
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

TEST(GainParams, AnErrorNamesTheConfigKeyInItsUnit) {
  GainParams params;
  params.camera.hfov = core::degToRad(400);  // read from gain.camera_hfov_deg
  try {
    params.validate();
    FAIL() << "expected core::ParamError";
  } catch (const core::ParamError& e) {
    EXPECT_EQ(e.key(), "camera_hfov_deg");
    EXPECT_EQ(e.problem(), "must be in [1, 360] (got 400)");
  }
  params = GainParams{};  // the bounds pass as a file gives them, in degrees
  params.depth_sensor.hfov = core::degToRad(360);
  params.depth_sensor.vfov = core::degToRad(180);
  params.ray_step = core::degToRad(0.1);
  EXPECT_NO_THROW(params.validate());
}

}  // namespace
}  // namespace swap::planner
