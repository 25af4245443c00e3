#include "map/voxel_types.hpp"

#include <cmath>
#include <sstream>

namespace swap::map {

const char* toString(VoxelClass c) {
  switch (c) {
    case VoxelClass::kUnknown: return "unknown";
    case VoxelClass::kFree: return "free";
    case VoxelClass::kOccupied: return "occupied";
  }
  return "invalid";
}

KeyBox keyBoxOf(const octomap::OcTree& tree, const Bounds& bounds) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(bounds.min(i)) || !std::isfinite(bounds.max(i)) || bounds.min(i) > bounds.max(i)) {
      std::ostringstream msg;
      msg << "mapping bounds invalid on axis " << i << ": min " << bounds.min(i) << ", max " << bounds.max(i);
      throw MappingError(msg.str());
    }
  }
  // Guard the float-to-int conversion inside coordToKey against huge values.
  const double half_extent = tree.getResolution() * 32768.0;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(bounds.min(i)) >= half_extent || std::fabs(bounds.max(i)) >= half_extent) {
      std::ostringstream msg;
      msg << "mapping bounds " << bounds.min << " .. " << bounds.max << " exceed the octree extent +-" << half_extent
          << " m at resolution " << tree.getResolution();
      throw MappingError(msg.str());
    }
  }
  KeyBox box;
  if (!tree.coordToKeyChecked(bounds.min, box.min) || !tree.coordToKeyChecked(bounds.max, box.max)) {
    std::ostringstream msg;
    msg << "mapping bounds " << bounds.min << " .. " << bounds.max << " exceed the octree key range at resolution "
        << tree.getResolution();
    throw MappingError(msg.str());
  }
  return box;
}

KeyBox fullKeyBox() {
  // coordToKeyChecked accepts keys in [0, 2 * 32768).
  return KeyBox{octomap::OcTreeKey(0, 0, 0), octomap::OcTreeKey(65535, 65535, 65535)};
}

}  // namespace swap::map
