#pragma once
// A dense voxel grid over the exploration bounds, mirroring the OctoMap replica at its finest
// resolution. Planning queries touch millions of voxels per iteration (gain ray casts, inflated
// collision checks); a flat array answers each in a few nanoseconds where an octree lookup costs
// a descent of 16 levels. Kept in sync from snapshots (leaf iteration) and updates (changed keys).

#include <octomap/OcTree.h>

#include <cstdint>
#include <vector>

#include "core/geometry.hpp"

namespace swap::planner {

enum class Cell : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Integer cell index inside the grid.
struct Index {
  int x = 0, y = 0, z = 0;
};

class OccupancyGrid {
 public:
  /// A grid covering `bounds` with cells of `resolution` aligned to the OctoMap key grid.
  OccupancyGrid(const core::Aabb& bounds, double resolution);

  /// Rebuilds every cell from a tree (unknown where the tree has no node).
  void assign(const octomap::OcTree& tree);
  /// Sets the cell of one finest-level key (outside the grid: ignored); the map replica's
  /// VoxelSink says free or occupied by the tree's threshold.
  void set(const octomap::OcTreeKey& key, Cell c);

  const core::Aabb& bounds() const { return bounds_; }
  double resolution() const { return resolution_; }
  int sizeX() const { return nx_; }
  int sizeY() const { return ny_; }
  int sizeZ() const { return nz_; }

  bool inside(const Index& i) const { return i.x >= 0 && i.y >= 0 && i.z >= 0 && i.x < nx_ && i.y < ny_ && i.z < nz_; }
  bool inside(const core::Vec3& p) const { return inside(indexOf(p)); }
  Index indexOf(const core::Vec3& p) const;
  core::Vec3 centre(const Index& i) const;
  size_t linear(const Index& i) const { return (static_cast<size_t>(i.z) * ny_ + i.y) * nx_ + i.x; }
  /// Cell state; outside the grid everything is unknown.
  Cell at(const Index& i) const { return inside(i) ? static_cast<Cell>(cells_[linear(i)] & 3) : Cell::kUnknown; }
  Cell at(const core::Vec3& p) const { return at(indexOf(p)); }
  /// Cell state by linear index (which must be inside: linear(i) of an inside i).
  Cell atLinear(size_t linear) const { return static_cast<Cell>(cells_[linear] & 3); }
  bool seenByCameraLinear(size_t linear) const { return (cells_[linear] & kSeenBit) != 0; }

  /// Camera marks for occupied cells (GBPlannerMod's "seen by the camera").
  bool seenByCamera(const Index& i) const { return inside(i) && (cells_[linear(i)] & kSeenBit); }
  void markSeenByCamera(const Index& i) {
    if (inside(i)) cells_[linear(i)] |= kSeenBit;
  }

  uint64_t count(Cell c) const;
  double cellVolume() const { return resolution_ * resolution_ * resolution_; }

 private:
  static constexpr uint8_t kSeenBit = 4;
  void setCell(const Index& i, Cell c) {
    auto& v = cells_[linear(i)];
    v = static_cast<uint8_t>((v & ~3u) | static_cast<uint8_t>(c));
  }

  core::Aabb bounds_;
  double resolution_;
  core::Vec3 origin_;  // corner of cell (0,0,0), on the OctoMap key grid
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<uint8_t> cells_;
  octomap::OcTreeKey origin_key_;
};

}  // namespace swap::planner
