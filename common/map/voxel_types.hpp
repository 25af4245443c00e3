// Small value types shared by the mapping core: the exploration volume, key boxes, voxel classes
// and Morton (z-order) codes of OctoMap keys.
#pragma once

#include <octomap/OcTree.h>
#include <octomap/OcTreeKey.h>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace swap::map {

/// Setup error: bad parameters, a resolution mismatch, an impossible bounds box.
class MappingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Occupancy class of one voxel at the finest resolution.
enum class VoxelClass : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Name for logs and reports ("unknown", "free", "occupied").
const char* toString(VoxelClass c);

/// Axis-aligned box in metres (world frame), min <= max on every axis.
struct Bounds {
  octomap::point3d min;
  octomap::point3d max;

  /// True if p lies inside (closed box).
  bool contains(const octomap::point3d& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y() && p.z() >= min.z() &&
           p.z() <= max.z();
  }
};

/// Inclusive box in key space; a voxel belongs to it when its key lies in [min, max] on every axis.
struct KeyBox {
  octomap::OcTreeKey min;
  octomap::OcTreeKey max;

  bool contains(const octomap::OcTreeKey& k) const {
    return k[0] >= min[0] && k[0] <= max[0] && k[1] >= min[1] && k[1] <= max[1] && k[2] >= min[2] &&
           k[2] <= max[2];
  }
  /// Number of finest-resolution voxels in the box.
  uint64_t voxelCount() const {
    return uint64_t(max[0] - min[0] + 1) * uint64_t(max[1] - min[1] + 1) * uint64_t(max[2] - min[2] + 1);
  }
};

/// Key box of the voxels touching `bounds` (OctoMap's own BBX convention: coordToKey of the corners).
/// Throws MappingError if the box is inverted, not finite or outside the tree's key range.
KeyBox keyBoxOf(const octomap::OcTree& tree, const Bounds& bounds);

/// Key box of the whole addressable key space of a depth-16 tree (an "unbounded" map).
KeyBox fullKeyBox();

/// Class of a node by the tree's occupancy threshold (null node = unknown).
inline VoxelClass classOf(const octomap::OcTree& tree, const octomap::OcTreeNode* node) {
  if (node == nullptr) return VoxelClass::kUnknown;
  return tree.isNodeOccupied(node) ? VoxelClass::kOccupied : VoxelClass::kFree;
}

/// Class of the voxel at key (finest resolution; pruned parents count for their children).
inline VoxelClass classAt(const octomap::OcTree& tree, const octomap::OcTreeKey& key) {
  return classOf(tree, tree.search(key));
}

namespace morton {

/// Spreads the 16 bits of v so that bit i lands on bit 3i.
inline uint64_t spread3(uint64_t v) {
  v &= 0xFFFFull;
  v = (v | (v << 16)) & 0x0000FF0000FFull;
  v = (v | (v << 8)) & 0x00F00F00F00Full;
  v = (v | (v << 4)) & 0x0C30C30C30C3ull;
  v = (v | (v << 2)) & 0x249249249249ull;
  return v;
}

/// Inverse of spread3.
inline uint64_t compact3(uint64_t v) {
  v &= 0x249249249249ull;
  v = (v | (v >> 2)) & 0x0C30C30C30C3ull;
  v = (v | (v >> 4)) & 0x00F00F00F00Full;
  v = (v | (v >> 8)) & 0x0000FF0000FFull;
  v = (v | (v >> 16)) & 0xFFFFull;
  return v;
}

/// 48-bit Morton code whose 3-bit groups, read from the top, are OctoMap child indices:
/// sorting by it is a depth-first traversal of the octree in child order.
inline uint64_t encode(const octomap::OcTreeKey& k) {
  return spread3(k[0]) | (spread3(k[1]) << 1) | (spread3(k[2]) << 2);
}

inline octomap::OcTreeKey decode(uint64_t m) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(compact3(m)),
                            static_cast<octomap::key_type>(compact3(m >> 1)),
                            static_cast<octomap::key_type>(compact3(m >> 2)));
}

}  // namespace morton
}  // namespace swap::map
