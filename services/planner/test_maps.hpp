#pragma once
// Small hand-made maps for planner tests: an OcTree filled box by box, mirrored into a grid.
#include <octomap/OcTree.h>

#include "planner/occupancy_grid.hpp"

namespace swap::planner::testmaps {

/// Sets every finest cell of the box [lo, hi] to free or occupied.
inline void fill(octomap::OcTree& tree, const core::Vec3& lo, const core::Vec3& hi, bool occupied) {
  const double r = tree.getResolution();
  for (double x = lo.x() + r / 2; x < hi.x(); x += r)
    for (double y = lo.y() + r / 2; y < hi.y(); y += r)
      for (double z = lo.z() + r / 2; z < hi.z(); z += r)
        tree.setNodeValue(x, y, z, occupied ? tree.getClampingThresMaxLog() : tree.getClampingThresMinLog(), true);
  tree.updateInnerOccupancy();
}

inline OccupancyGrid gridOf(const octomap::OcTree& tree, const core::Aabb& bounds) {
  OccupancyGrid grid(bounds, tree.getResolution());
  grid.assign(tree);
  return grid;
}

}  // namespace swap::planner::testmaps
