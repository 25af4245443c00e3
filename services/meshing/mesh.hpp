// Triangle mesh of one semantic, shared by every part of swap_meshing.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

namespace swap::meshing {

/// Three vertex indices, counter-clockwise seen from the side the face normal points to.
using Face = std::array<std::uint32_t, 3>;

/// Indexed triangle mesh with one unit normal per face (outward: toward the observed side).
struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Face> faces;
  std::vector<Eigen::Vector3f> face_normals;

  /// True when the mesh has no faces.
  bool empty() const { return faces.empty(); }
  /// Centroid of face f.
  Eigen::Vector3f faceCentroid(std::size_t f) const;
  /// Area of face f in m^2.
  float faceArea(std::size_t f) const;
  /// Sum of face areas in m^2.
  double surfaceArea() const;
};

/// Recomputes face_normals from the vertex winding (zero vector for degenerate faces).
void computeFaceNormals(Mesh& mesh);

/// Drops vertices no face references and renumbers the faces.
void removeUnreferencedVertices(Mesh& mesh);

/// Axis-aligned bounding box of a point set (empty box for no points).
Eigen::AlignedBox3f boundingBox(const std::vector<Eigen::Vector3f>& points);

}  // namespace swap::meshing
