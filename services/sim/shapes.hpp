// Tessellation of the world file's primitive shapes into closed (or open-ended) triangle meshes
// in the object's own frame, with counter-clockwise triangles seen from outside (outward normals).
#pragma once

#include "sim/types.hpp"

#include <vector>

namespace swap::sim {

/// How finely curved shapes are cut into facets.
struct TessellationParams {
  double angle_step_deg = 6.0;  ///< max angle per facet around a curve
  double min_edge_m = 0.05;     ///< facets on small radii are not made shorter than this
  int min_segments = 8;         ///< never fewer facets around a full circle
};

/// Which ends of a cylinder (or pipe, partial torus) are closed.
enum class CapMode { kNone, kBoth, kTop, kBottom };

/// Axis-aligned box of the given edge lengths, centred at the origin.
IndexedMesh makeBox(const Eigen::Vector3d& size);
/// Cylinder along +z centred at the origin; Top is the +z end.
IndexedMesh makeCylinder(double radius, double height, CapMode caps, const TessellationParams& tess);
/// Sphere centred at the origin.
IndexedMesh makeSphere(double radius, const TessellationParams& tess);
/// Tube of the given radius along a polyline with mitred joints; caps close the first/last end.
/// Throws std::invalid_argument for fewer than 2 points, repeated points or turns sharper than 120 deg.
IndexedMesh makePipe(double radius, const std::vector<Eigen::Vector3d>& points, CapMode caps,
                     const TessellationParams& tess);
/// Torus (or an elbow when sweep < 2 pi) around +z in the xy plane, sweeping counter-clockwise
/// from +x; caps close the ends of a partial sweep (Bottom = start, Top = end).
IndexedMesh makeTorus(double major_radius, double minor_radius, double sweep_rad, CapMode caps,
                      const TessellationParams& tess);

/// Number of facets for an arc of `angle_rad` at `radius`.
int segmentCount(double angle_rad, double radius, const TessellationParams& tess);

}  // namespace swap::sim
