// The simulated world: bounds, start pose and objects, tessellated into one triangle soup.
// File format: services/sim/WORLD_FORMAT.md.
#pragma once

#include "sim/shapes.hpp"
#include "sim/types.hpp"

#include <string>
#include <vector>

namespace swap::sim {

/// One object of the world file, with the range of its triangles in the soup.
struct WorldObject {
  std::string name;
  int32_t semantic_id = 0;       ///< 0 = not a semantic
  std::string semantic_class;    ///< free text, e.g. "storage_tank"
  std::string shape;             ///< box, cylinder, sphere, pipe, torus, elbow, mesh
  uint32_t first_triangle = 0;
  uint32_t triangle_count = 0;
  double area_m2 = 0.0;
  Eigen::AlignedBox3d aabb;      ///< world frame
};

/// A semantic of interest: id, class, owning object, surface area.
struct SemanticInfo {
  int32_t id = 0;
  std::string semantic_class;
  std::string object_name;
  double area_m2 = 0.0;
};

/// Parsed, tessellated world.
struct World {
  std::string source;            ///< file path (or name given to parseWorld)
  std::string name;
  Eigen::AlignedBox3d bounds;    ///< exploration volume
  Pose4 start;
  std::vector<WorldObject> objects;
  TriangleSoup soup;

  /// Semantics sorted by id.
  std::vector<SemanticInfo> semantics() const;
};

/// Reads and tessellates a world file; throws WorldError naming file, object and key.
World loadWorld(const std::string& path, const TessellationParams& tess = {});

/// Same from YAML text; mesh paths are resolved against `base_dir`.
World parseWorld(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir,
                 const TessellationParams& tess = {});

}  // namespace swap::sim
