// Surface reconstruction with CGAL's Advancing Front Surface Reconstruction (AFSR).
// CGAL stays inside afsr_reconstructor.cpp; this header exposes Eigen / std types only.
#pragma once

#include "meshing/mesh.hpp"

#include <string>
#include <vector>

namespace swap::meshing {

/// Outcome of a reconstruction; anything but kOk means "no mesh", with a diagnostic text.
enum class ReconstructionStatus {
  kOk,
  kTooFewPoints,   ///< fewer than AfsrParams::min_points (after de-duplication)
  kNonFinite,      ///< a NaN / inf coordinate reached the reconstructor
  kCollinear,      ///< all points on one line (Delaunay dimension 1) or identical (dimension 0)
  kCoplanar,       ///< all points exactly on one plane (Delaunay dimension 2)
  kNoSurface,      ///< AFSR ran but selected no facet (e.g. every candidate over the edge bound)
  kBackendError,   ///< CGAL threw (precondition, assertion or bad_alloc); see diagnostic
};

/// Short stable name of a status, e.g. "coplanar".
const char* toString(ReconstructionStatus status);

/// AFSR parameters (CGAL manual, "Advancing Front Surface Reconstruction").
struct AfsrParams {
  /// Candidate facets outside the beta-wedge whose Delaunay-sphere radius exceeds this many times
  /// the radius of the adjacent surface facet are rejected. CGAL's default 5; smaller values
  /// leave more holes at sharp features, larger values bridge gaps more readily.
  double radius_ratio_bound = 5.0;
  /// Half-angle (rad) of the wedge in which only the radius decides plausibility. CGAL default
  /// 0.52 (~30 deg): dihedral angles within 180 +- 30 deg between neighbours are "flat enough".
  double beta_rad = 0.52;
  /// Facets with any edge longer than the bound are never created, so AFSR leaves real gaps in the
  /// data open as holes instead of bridging them. The bound is the larger of max_edge_length_m
  /// and max_edge_spacing_factor times the cloud's own point spacing (the 90th percentile of the
  /// distance of a point to its nearest neighbour, from the Delaunay triangulation): a cloud sampled more
  /// sparsely than the caller assumed still meshes. Both <= 0: unbounded.
  double max_edge_length_m = 0.0;
  double max_edge_spacing_factor = 0.0;
  /// Minimum number of distinct points to attempt a reconstruction.
  std::size_t min_points = 10;
};

/// Faces found by AFSR, as indices into the input point vector.
struct ReconstructionResult {
  ReconstructionStatus status = ReconstructionStatus::kNoSurface;
  std::string diagnostic;   ///< human-readable reason when status != kOk
  std::vector<Face> faces;  ///< winding as produced by CGAL (orientation is fixed later)
  double point_spacing_m = 0.0;  ///< 90th percentile nearest-neighbour distance of the input
  double edge_bound_m = 0.0;     ///< the edge length bound used (0: unbounded)
  double delaunay_ms = 0.0; ///< 3-D Delaunay construction
  double afsr_ms = 0.0;     ///< advancing front on that triangulation
};

/// Moves every point onto a quadric (jet) fitted to its `neighbours` nearest points (CGAL's
/// jet_smooth_point_set): the shell of noisy returns a surface leaves, several voxels thick for a
/// stereo camera's far range, thins to the surface before AFSR meshes it. Fewer points than
/// neighbours + 1, or a failed fit, leave the points as they are.
std::vector<Eigen::Vector3f> jetSmooth(const std::vector<Eigen::Vector3f>& points, int neighbours);

/// Runs Delaunay + AFSR on points; never throws for bad geometry (returns a status instead).
ReconstructionResult reconstructSurface(const std::vector<Eigen::Vector3f>& points, const AfsrParams& params);

/// Throws std::invalid_argument naming the field when params are out of range.
void validate(const AfsrParams& params);

}  // namespace swap::meshing
