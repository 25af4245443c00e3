// Per-semantic accumulation, meshing, holes and camera coverage (paper III-A).
//
// Threading: addPoints / addOrientedPoints (ingestion thread), remesh (worker) and
// markCameraView / snapshot (any thread) may run concurrently. addPoints only appends under a
// per-semantic lock (plus an occasional amortised compaction); remesh copies the cloud, builds
// the mesh without holding any lock, then swaps it in and carries the inspection marks over.
#pragma once

#include "meshing/afsr_reconstructor.hpp"
#include "meshing/coverage.hpp"
#include "meshing/mesh.hpp"
#include "meshing/mesh_topology.hpp"
#include "meshing/subsampler.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>
#include <utility>
#include <vector>

namespace swap::meshing {

/// How one cloud becomes a mesh: voxel subsampling, AFSR, orientation, holes.
struct MeshingParams {
  /// Subsampling voxel (m) before AFSR; sets mesh resolution and cost. AFSR costs ~5-15 us per
  /// subsampled point (Delaunay about a third), and a surface of area A gives ~A / leaf^2 points,
  /// so cost grows with 1/leaf^2. 0.2 m (the paper's simulation voxel size) keeps a typical plant
  /// semantic (a 3 m x 5 m tank, ~60 m^2, ~1.7k vertices) near the paper's 24 ms per mesh;
  /// 0.1 m gives 4x the faces for ~3x the time (see tools/bench/meshing_bench.cpp).
  float leaf_m = 0.2f;
  /// AFSR never creates an edge longer than this factor times the larger of leaf_m and the
  /// subsampled cloud's own point spacing, so unobserved areas stay holes: neighbouring voxel
  /// centroids are up to ~2 leaves apart, and a cloud sampled more sparsely than the leaf (a real
  /// scan at a fine leaf) must still mesh.
  float max_edge_length_factor = 4.0f;
  /// After the voxel grid, centroids closer than factor * leaf_m are merged (see
  /// mergeClosePoints: surfaces along voxel planes otherwise mesh as a zig-zag). 0 disables.
  float merge_radius_factor = 0.5f;
  /// Before the merge, each centroid moves onto a jet fitted to this many nearest ones (jetSmooth:
  /// a noisy sensor's thick shell of returns thins to its surface). 0 disables.
  int smoothing_neighbours = 0;
  double radius_ratio_bound = 5.0;  ///< AFSR, CGAL default; see AfsrParams
  double beta_rad = 0.52;           ///< AFSR, CGAL default; see AfsrParams
  std::size_t min_points = 10;      ///< fewer subsampled points: kTooFewPoints, no mesh
  HoleParams holes;                 ///< threshold below which a gap is not a hole
};

/// Throws core::ParamError naming the key as in the meshing config (std::invalid_argument for the
/// AFSR's own parameters).
void validate(const MeshingParams& params);

/// Wall-clock cost of one mesh update, ms.
struct MeshTimings {
  double subsample_ms = 0.0;
  double reconstruct_ms = 0.0;  ///< Delaunay + AFSR
  double delaunay_ms = 0.0;     ///< of which the 3-D Delaunay triangulation
  double topology_ms = 0.0;     ///< orientation + boundary edges + holes
  double total_ms = 0.0;
};

/// A mesh built from one cloud.
struct MeshBuild {
  ReconstructionStatus status = ReconstructionStatus::kNoSurface;
  std::string diagnostic;
  std::size_t input_points = 0;
  std::size_t subsampled_points = 0;
  double point_spacing_m = 0.0;  ///< 90th percentile nearest-neighbour distance of the subsampled points
  double edge_bound_m = 0.0;     ///< longest edge AFSR was allowed
  Mesh mesh;  ///< empty unless status == kOk
  BoundaryAnalysis boundary;
  OrientationStats orientation;
  MeshTimings timings;
};

/// Subsample + AFSR + orient + holes for one cloud (view_dirs may be empty: geometric orientation).
MeshBuild buildMesh(const OrientedCloud& cloud, const MeshingParams& params);

/// Everything the mesher needs.
struct MesherParams {
  MeshingParams meshing;
  CoverageParams coverage;
  /// Exploration bounds; points outside are rejected (counted). Unset: unbounded.
  std::optional<Eigen::AlignedBox3f> bounds;
  /// Points farther than this from their sensor origin are rejected (counted); 0: no limit.
  float max_point_range_m = 0.0f;
  /// Crop on the semantic's running bounding box: a point that would stretch the box beyond this
  /// size on any axis is rejected as out of bounds (mislabelled far returns would otherwise blow
  /// up the voxel extent and the mesh). 0: no limit.
  float max_semantic_extent_m = 0.0f;
  /// Stored points per semantic before the store is voxel-compacted (memory bound, ~24 B/point).
  std::size_t max_points_per_semantic = 300000;
  /// First compaction voxel (m); grows by 1.5x whenever compaction cannot reach 3/4 of the cap.
  float store_leaf_m = 0.02f;
  /// Inspection marks move to new faces within this distance after a re-mesh; <= 0: leaf_m.
  float mark_transfer_tolerance_m = 0.0f;
};

/// Throws core::ParamError naming the key as in the meshing config (the coverage's under
/// `coverage.`); the service's ranges, narrower than MeshingParams's for `leaf` and `holes.min_edges`.
void validate(const MesherParams& params);

/// Result of adding one batch of points.
struct AddResult {
  std::size_t accepted = 0;
  std::size_t rejected_non_finite = 0;
  std::size_t rejected_out_of_bounds = 0;
  std::size_t rejected_out_of_range = 0;
};

/// Accumulated cloud of one semantic.
struct CloudStats {
  std::size_t stored_points = 0;
  std::uint64_t accepted_total = 0;
  std::uint64_t rejected_non_finite = 0;
  std::uint64_t rejected_out_of_bounds = 0;
  std::uint64_t rejected_out_of_range = 0;
  std::size_t compactions = 0;
  float store_leaf_m = 0.0f;      ///< current compaction voxel
  Eigen::AlignedBox3f bounds;     ///< running bounding box of accepted points
  std::uint64_t version = 0;      ///< increments with every accepted batch
};

/// Outcome of one remesh call.
struct RemeshReport {
  ReconstructionStatus status = ReconstructionStatus::kTooFewPoints;
  std::string diagnostic;
  bool mesh_replaced = false;  ///< false: the previous mesh (if any) is kept
  std::size_t input_points = 0;
  std::size_t subsampled_points = 0;
  std::size_t faces = 0;
  std::size_t holes = 0;
  std::size_t transferred_inspected = 0;  ///< new faces that inherited an inspection mark
  MeshTimings timings;
};

/// Latest state of one semantic, copied out for publishing.
struct SemanticSnapshot {
  std::uint32_t semantic_id = 0;
  std::uint64_t mesh_version = 0;   ///< increments when the mesh is replaced
  std::uint64_t cloud_version = 0;  ///< cloud version the mesh was built from
  ReconstructionStatus last_status = ReconstructionStatus::kTooFewPoints;
  std::string last_diagnostic;
  Mesh mesh;
  BoundaryAnalysis boundary;
  FaceCoverage coverage;
  CloudStats cloud;
};

/// The set of semantic meshes.
class SemanticMesher {
 public:
  /// Throws std::invalid_argument for bad params.
  explicit SemanticMesher(MesherParams params);
  ~SemanticMesher();
  SemanticMesher(const SemanticMesher&) = delete;
  SemanticMesher& operator=(const SemanticMesher&) = delete;

  /// Appends one scan's points of a semantic, seen from sensor_origin. Cheap, thread-safe.
  AddResult addPoints(std::uint32_t semantic_id, const std::vector<Eigen::Vector3f>& points,
                      const Eigen::Vector3f& sensor_origin);
  /// Appends points with their own unit toward-sensor directions (e.g. restoring a saved cloud).
  AddResult addOrientedPoints(std::uint32_t semantic_id, const OrientedCloud& cloud);

  /// Camera marks saved by an earlier run (a mesh with its coverage): carried onto the semantic's
  /// next mesh as a remesh carries its own marks. Throws std::invalid_argument when the coverage
  /// does not match the mesh.
  void restoreMarks(std::uint32_t semantic_id, Mesh mesh, FaceCoverage coverage);

  /// Rebuilds the semantic's mesh from its cloud; marks survive. Thread-safe; heavy.
  RemeshReport remesh(std::uint32_t semantic_id);

  /// Marks the faces of one semantic inspected by a view. external may be null. Throws
  /// std::invalid_argument for an invalid view.
  ViewMarkResult markCameraView(std::uint32_t semantic_id, const CameraView& view, const Occluder* external = nullptr);
  /// Marks every semantic's faces for one view.
  std::vector<std::pair<std::uint32_t, ViewMarkResult>> markCameraViewAll(const CameraView& view,
                                                                          const Occluder* external = nullptr);

  /// Copy of a semantic's state, or nullopt for an unknown id.
  std::optional<SemanticSnapshot> snapshot(std::uint32_t semantic_id) const;
  /// Copy of a semantic's stored cloud (for persistence), empty for an unknown id.
  OrientedCloud cloud(std::uint32_t semantic_id) const;
  /// Cloud statistics, or nullopt for an unknown id.
  std::optional<CloudStats> cloudStats(std::uint32_t semantic_id) const;

  /// All known semantic ids, ascending.
  std::vector<std::uint32_t> semanticIds() const;
  /// Ids with points added since their last remesh, ascending.
  std::vector<std::uint32_t> dirtySemantics() const;

  const MesherParams& params() const { return params_; }

 private:
  struct Semantic;
  std::shared_ptr<Semantic> find(std::uint32_t semantic_id) const;
  std::shared_ptr<Semantic> findOrCreate(std::uint32_t semantic_id);
  std::size_t appendLocked(Semantic& semantic, OrientedCloud&& batch);

  MesherParams params_;
  mutable std::shared_mutex map_mutex_;
  std::map<std::uint32_t, std::shared_ptr<Semantic>> semantics_;
};

}  // namespace swap::meshing
