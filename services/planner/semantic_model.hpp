#pragma once
// What the semantic planners know of one semantic: its mesh (outward normals), which faces the
// camera has already inspected, its boundary edges grouped into holes, and its oriented box.

#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"

namespace swap::planner {

struct BoundaryEdge {
  uint32_t v0 = 0, v1 = 0;  ///< in the winding of its face
  uint32_t face = 0;        ///< the single face the edge belongs to
};

struct SemanticModel {
  uint32_t id = 0;
  std::vector<core::Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> faces;  ///< counter-clockwise seen from outside
  std::vector<uint8_t> inspected;              ///< per face
  std::vector<BoundaryEdge> hole_edges;        ///< boundary edges of holes above the size threshold
  core::Pose box_pose;                         ///< oriented bounding box
  core::Vec3 box_half_extent = core::Vec3::Zero();

  core::Vec3 centroid(size_t f) const {
    return (vertices[faces[f][0]] + vertices[faces[f][1]] + vertices[faces[f][2]]) / 3.0;
  }
  /// Unit outward normal (from the winding); zero for a degenerate face.
  core::Vec3 normal(size_t f) const {
    const core::Vec3 n = (vertices[faces[f][1]] - vertices[faces[f][0]]).cross(vertices[faces[f][2]] - vertices[faces[f][0]]);
    const double l = n.norm();
    return l > 1e-12 ? core::Vec3(n / l) : core::Vec3::Zero();
  }
  double area(size_t f) const {
    return 0.5 * (vertices[faces[f][1]] - vertices[faces[f][0]]).cross(vertices[faces[f][2]] - vertices[faces[f][0]]).norm();
  }
  core::Vec3 meshCentre() const {
    core::Vec3 c = core::Vec3::Zero();
    for (const auto& v : vertices) c += v;
    return vertices.empty() ? c : core::Vec3(c / static_cast<double>(vertices.size()));
  }
  /// Checks indices and sizes; returns an empty string when consistent, else the problem.
  std::string validate() const;
};

inline std::string SemanticModel::validate() const {
  const auto n = vertices.size();
  for (const auto& v : vertices)
    if (!v.allFinite()) return "non-finite vertex";
  for (const auto& f : faces)
    for (auto i : f)
      if (i >= n) return "face index out of range";
  if (inspected.size() != faces.size()) return "inspected flags do not match the face count";
  for (const auto& e : hole_edges)
    if (e.v0 >= n || e.v1 >= n || e.face >= faces.size()) return "boundary edge index out of range";
  return "";
}

}  // namespace swap::planner
