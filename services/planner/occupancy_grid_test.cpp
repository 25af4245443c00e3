#include "planner/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include "planner/test_maps.hpp"

namespace swap::planner {
namespace {

using core::Vec3;

TEST(OccupancyGrid, MirrorsTreeIncludingPrunedLeaves) {
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(3.2, 3.2, 3.2), false);  // prunes into large free leaves
  testmaps::fill(tree, Vec3(1, 1, 1), Vec3(1.2, 1.2, 1.2), true);
  const auto grid = testmaps::gridOf(tree, {Vec3(-1, -1, -1), Vec3(5, 5, 5)});
  EXPECT_EQ(grid.at(Vec3(0.5, 0.5, 0.5)), Cell::kFree);
  EXPECT_EQ(grid.at(Vec3(3.1, 3.1, 3.1)), Cell::kFree);
  EXPECT_EQ(grid.at(Vec3(1.1, 1.1, 1.1)), Cell::kOccupied);
  EXPECT_EQ(grid.at(Vec3(4, 4, 4)), Cell::kUnknown);
  EXPECT_EQ(grid.at(Vec3(-0.5, 0.5, 0.5)), Cell::kUnknown);
  EXPECT_EQ(grid.at(Vec3(100, 0, 0)), Cell::kUnknown);  // outside the grid
  EXPECT_EQ(grid.count(Cell::kOccupied), 1u);
  EXPECT_EQ(grid.count(Cell::kFree), 16u * 16 * 16 - 1);
}

TEST(OccupancyGrid, UpdatesFromKeysAndKeepsCameraMarks) {
  octomap::OcTree tree(0.2);
  OccupancyGrid grid({Vec3(0, 0, 0), Vec3(2, 2, 2)}, 0.2);
  const auto key = tree.coordToKey(1.1, 1.1, 1.1);
  grid.set(key, Cell::kOccupied);
  EXPECT_EQ(grid.at(Vec3(1.1, 1.1, 1.1)), Cell::kOccupied);
  const auto i = grid.indexOf(Vec3(1.1, 1.1, 1.1));
  grid.markSeenByCamera(i);
  grid.set(key, Cell::kFree);
  EXPECT_EQ(grid.at(i), Cell::kFree);
  EXPECT_TRUE(grid.seenByCamera(i));
  grid.set(tree.coordToKey(50, 50, 50), Cell::kOccupied);  // outside: ignored
  EXPECT_EQ(grid.count(Cell::kOccupied), 0u);
}

TEST(OccupancyGrid, RejectsBadGeometry) {
  EXPECT_THROW(OccupancyGrid({Vec3(0, 0, 0), Vec3(0, 1, 1)}, 0.2), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid({Vec3(0, 0, 0), Vec3(1, 1, 1)}, 0.0), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid({Vec3(0, 0, 0), Vec3(1e5, 1e5, 1e5)}, 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace swap::planner
