// Mesh topology: consistent outward orientation, boundary edges and holes.
#pragma once

#include "meshing/mesh.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace swap::meshing {

/// What orientFaces did.
struct OrientationStats {
  std::size_t components = 0;                ///< edge-connected face components
  std::size_t non_orientable_components = 0; ///< oriented face by face instead (e.g. Moebius-like)
  std::size_t flipped_faces = 0;             ///< faces whose winding was reversed
  std::size_t oriented_by_views = 0;         ///< components decided by sensor view directions
  std::size_t oriented_by_geometry = 0;      ///< components decided by signed volume / centroid
};

/// Makes the winding consistent per connected component, then points each component's normals
/// toward the side the sensor saw it from: area-weighted vote of dot(normal, view direction)
/// with the per-vertex unit vectors toward the sensor (vertex_view_dirs, indexed like
/// mesh.vertices; may be empty). Without a usable vote a closed component is oriented by signed
/// volume (outward) and an open one away from its centroid. Recomputes mesh.face_normals.
OrientationStats orientFaces(Mesh& mesh, const std::vector<Eigen::Vector3f>& vertex_view_dirs);

/// An edge with exactly one incident face.
struct BoundaryEdge {
  std::uint32_t v0 = 0;    ///< in the winding direction of its face
  std::uint32_t v1 = 0;
  std::uint32_t face = 0;  ///< the boundary face
};

/// A connected chain or loop of boundary edges.
struct Hole {
  std::vector<std::uint32_t> edges;  ///< indices into BoundaryAnalysis::boundary_edges
  std::vector<std::uint32_t> faces;  ///< boundary faces along the hole (unique, sorted)
  double perimeter_m = 0.0;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< edge-length-weighted midpoint mean
  bool closed_loop = false;  ///< every hole vertex has exactly two boundary edges
  std::size_t edgeCount() const { return edges.size(); }
};

/// Which gaps count as holes to plan for; smaller ones are ignored (paper III-C, "small gaps").
struct HoleParams {
  /// Gaps with a shorter perimeter are ignored: 1 m is a gap of ~0.3 m across, i.e. a missing
  /// face or two at the default 0.2 m leaf, which the next scans fill anyway.
  double min_perimeter_m = 1.0;
  std::size_t min_edges = 4;  ///< gaps with fewer boundary edges are ignored
};

/// Boundary edges of a mesh grouped into holes.
struct BoundaryAnalysis {
  std::vector<BoundaryEdge> boundary_edges;  ///< all of them, including those of ignored gaps
  std::vector<Hole> holes;                   ///< significant holes, largest perimeter first
  std::size_t ignored_gaps = 0;              ///< boundary components below the HoleParams threshold
  std::size_t ignored_gap_edges = 0;
  std::size_t non_manifold_edges = 0;        ///< edges with more than two faces (not boundary)
  /// True when no significant hole remains.
  bool closed() const { return holes.empty(); }
};

/// Finds boundary edges and groups them into holes. Throws std::invalid_argument for bad params.
BoundaryAnalysis analyseBoundary(const Mesh& mesh, const HoleParams& params);

/// Per face, the face across each edge k = (face[k], face[k+1]) or -1 for boundary / non-manifold.
std::vector<std::array<std::int32_t, 3>> faceNeighbours(const Mesh& mesh);

}  // namespace swap::meshing
