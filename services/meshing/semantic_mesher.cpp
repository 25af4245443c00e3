#include "meshing/semantic_mesher.hpp"

#include <algorithm>
#include <optional>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "core/params.hpp"

namespace swap::meshing {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

bool positiveFinite(float value) { return value > 0.0f && std::isfinite(value); }

}  // namespace

void validate(const MeshingParams& params) {
  // Keys as in the meshing config. The offline mode meshes real scans at leaves of millimetres: the
  // service's range of `leaf` is MesherParams's.
  core::ParamCheck()
      .above("leaf", params.leaf_m, 0)
      .range("max_edge_length_factor", params.max_edge_length_factor, {1, 100})
      .rule("merge_radius_factor", params.merge_radius_factor >= 0.0f && params.merge_radius_factor < 1.0f,
            "must be in [0, 1)")
      .range("min_points", static_cast<double>(params.min_points), {4, 1e6})
      .range("smoothing_neighbours", params.smoothing_neighbours, {0, 200})
      .range("holes.min_perimeter", params.holes.min_perimeter_m, {0, 1e3})
      .done();
  AfsrParams afsr;
  afsr.radius_ratio_bound = params.radius_ratio_bound;
  afsr.beta_rad = params.beta_rad;
  afsr.min_points = params.min_points;
  try {  // radius_ratio_bound and beta_rad, not in the config
    validate(afsr);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("MeshingParams: ") + e.what());
  }
}

void validate(const MesherParams& params) {
  // Keys as in the meshing config: first the service's ranges of two keys the offline mode takes
  // wider (MeshingParams: a leaf of a millimetre for a real scan, any hole edge count).
  core::ParamCheck()
      .range("leaf", params.meshing.leaf_m, {static_cast<float>(0.01), 2})  // the float a file's 0.01 becomes
      .range("holes.min_edges", static_cast<double>(params.meshing.holes.min_edges), {1, 1e6})
      .done();
  validate(params.meshing);
  try {
    validate(params.coverage);
  } catch (const core::ParamError& e) {
    throw core::ParamError("coverage." + e.key(), e.problem());
  }
  const auto& b = params.bounds;
  core::ParamCheck()
      .rule("bounds", !b || (!b->isEmpty() && b->min().allFinite() && b->max().allFinite()),
            "must be a finite, non-empty box")
      .range("max_point_range", params.max_point_range_m, {0, 1000})
      .range("max_semantic_extent", params.max_semantic_extent_m, {0, 1000})
      .range("max_points_per_semantic", static_cast<double>(params.max_points_per_semantic), {1000, 1e8})
      .rule("store_leaf_m", positiveFinite(params.store_leaf_m), "must be finite and > 0")
      .rule("mark_transfer_tolerance_m", std::isfinite(params.mark_transfer_tolerance_m),
            "must be finite (<= 0: leaf_m)")
      .done();
}

MeshBuild buildMesh(const OrientedCloud& cloud, const MeshingParams& params) {
  validate(params);
  const auto start = Clock::now();
  MeshBuild build;
  build.input_points = cloud.size();

  OrientedCloud sub = voxelDownsample(cloud, params.leaf_m);
  if (params.smoothing_neighbours > 0) sub.points = jetSmooth(sub.points, params.smoothing_neighbours);
  if (params.merge_radius_factor > 0.0f) sub = mergeClosePoints(sub, params.merge_radius_factor * params.leaf_m);
  build.subsampled_points = sub.size();
  build.timings.subsample_ms = msSince(start);

  const auto reconstruct_start = Clock::now();
  AfsrParams afsr;
  afsr.radius_ratio_bound = params.radius_ratio_bound;
  afsr.beta_rad = params.beta_rad;
  afsr.min_points = params.min_points;
  afsr.max_edge_length_m = static_cast<double>(params.max_edge_length_factor) * params.leaf_m;
  afsr.max_edge_spacing_factor = static_cast<double>(params.max_edge_length_factor);
  ReconstructionResult surface = reconstructSurface(sub.points, afsr);
  build.timings.reconstruct_ms = msSince(reconstruct_start);
  build.timings.delaunay_ms = surface.delaunay_ms;
  build.status = surface.status;
  build.diagnostic = std::move(surface.diagnostic);
  build.point_spacing_m = surface.point_spacing_m;
  build.edge_bound_m = surface.edge_bound_m;

  if (build.status == ReconstructionStatus::kOk) {
    const auto topology_start = Clock::now();
    build.mesh.vertices = std::move(sub.points);
    build.mesh.faces = std::move(surface.faces);
    build.orientation = orientFaces(build.mesh, sub.view_dirs);
    removeUnreferencedVertices(build.mesh);
    build.boundary = analyseBoundary(build.mesh, params.holes);
    build.timings.topology_ms = msSince(topology_start);
  }
  build.timings.total_ms = msSince(start);
  return build;
}

// ---------------------------------------------------------------------------------------------

struct SemanticMesher::Semantic {
  std::uint32_t id = 0;

  std::mutex remesh_mutex;  // one remesh at a time per semantic

  mutable std::mutex cloud_mutex;  // guards the cloud and its stats
  OrientedCloud cloud;
  CloudStats stats;
  std::uint64_t meshed_cloud_version = 0;

  mutable std::mutex mesh_mutex;  // guards everything below
  std::uint64_t mesh_version = 0;
  std::uint64_t mesh_cloud_version = 0;
  ReconstructionStatus last_status = ReconstructionStatus::kTooFewPoints;
  std::string last_diagnostic = "never meshed";
  Mesh mesh;
  BoundaryAnalysis boundary;
  FaceCoverage coverage;
  std::shared_ptr<const MeshOccluder> occluder;
  Eigen::AlignedBox3f mesh_bounds;
  std::optional<std::pair<Mesh, FaceCoverage>> restored_marks;  // of an earlier run, for the next mesh
};

SemanticMesher::SemanticMesher(MesherParams params) : params_(std::move(params)) { validate(params_); }

SemanticMesher::~SemanticMesher() = default;

std::shared_ptr<SemanticMesher::Semantic> SemanticMesher::find(std::uint32_t semantic_id) const {
  std::shared_lock lock(map_mutex_);
  const auto it = semantics_.find(semantic_id);
  return it == semantics_.end() ? nullptr : it->second;
}

std::shared_ptr<SemanticMesher::Semantic> SemanticMesher::findOrCreate(std::uint32_t semantic_id) {
  if (auto existing = find(semantic_id)) return existing;
  std::unique_lock lock(map_mutex_);
  auto& slot = semantics_[semantic_id];
  if (!slot) {
    slot = std::make_shared<Semantic>();
    slot->id = semantic_id;
    slot->stats.store_leaf_m = params_.store_leaf_m;
  }
  return slot;
}

std::size_t SemanticMesher::appendLocked(Semantic& semantic, OrientedCloud&& batch) {
  OrientedCloud& cloud = semantic.cloud;
  std::size_t cropped = 0;
  Eigen::AlignedBox3f& box = semantic.stats.bounds;
  const float max_extent = params_.max_semantic_extent_m;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const Eigen::Vector3f& p = batch.points[i];
    if (max_extent > 0.0f && !box.isEmpty() && (box.max().cwiseMax(p) - box.min().cwiseMin(p)).maxCoeff() > max_extent) {
      ++cropped;
      continue;
    }
    box.extend(p);
    cloud.points.push_back(p);
    cloud.view_dirs.push_back(batch.view_dirs[i]);
  }
  const std::size_t appended = batch.size() - cropped;
  semantic.stats.rejected_out_of_bounds += cropped;
  if (appended == 0) return cropped;
  semantic.stats.accepted_total += appended;
  ++semantic.stats.version;

  // Bounded memory: compact into store-leaf voxels; amortised O(1) per point because the store
  // shrinks to <= 3/4 of the cap each time, growing the voxel when the surface needs it.
  if (cloud.size() > params_.max_points_per_semantic) {
    const std::size_t target = params_.max_points_per_semantic * 3 / 4;
    cloud = voxelDownsample(cloud, semantic.stats.store_leaf_m);
    while (cloud.size() > target) {
      semantic.stats.store_leaf_m *= 1.5f;
      cloud = voxelDownsample(cloud, semantic.stats.store_leaf_m);
    }
    ++semantic.stats.compactions;
  }
  semantic.stats.stored_points = cloud.size();
  return cropped;
}

AddResult SemanticMesher::addPoints(std::uint32_t semantic_id, const std::vector<Eigen::Vector3f>& points,
                                    const Eigen::Vector3f& sensor_origin) {
  AddResult result;
  OrientedCloud batch;
  if (!sensor_origin.allFinite()) {
    result.rejected_non_finite = points.size();  // nothing from a scan with an unknown origin
  } else {
    batch.points.reserve(points.size());
    batch.view_dirs.reserve(points.size());
    const float max_range_sq = params_.max_point_range_m > 0.0f ? params_.max_point_range_m * params_.max_point_range_m : 0.0f;
    for (const Eigen::Vector3f& p : points) {
      if (!p.allFinite()) {
        ++result.rejected_non_finite;
        continue;
      }
      if (params_.bounds.has_value() && !params_.bounds->contains(p)) {
        ++result.rejected_out_of_bounds;
        continue;
      }
      const Eigen::Vector3f to_sensor = sensor_origin - p;
      const float range_sq = to_sensor.squaredNorm();
      if (max_range_sq > 0.0f && range_sq > max_range_sq) {
        ++result.rejected_out_of_range;
        continue;
      }
      batch.points.push_back(p);
      batch.view_dirs.push_back(range_sq > 0.0f ? Eigen::Vector3f(to_sensor / std::sqrt(range_sq)) : Eigen::Vector3f::Zero());
    }
  }
  result.accepted = batch.size();

  const auto semantic = findOrCreate(semantic_id);
  std::lock_guard lock(semantic->cloud_mutex);
  semantic->stats.rejected_non_finite += result.rejected_non_finite;
  semantic->stats.rejected_out_of_bounds += result.rejected_out_of_bounds;
  semantic->stats.rejected_out_of_range += result.rejected_out_of_range;
  if (!batch.empty()) {
    const std::size_t cropped = appendLocked(*semantic, std::move(batch));
    result.accepted -= cropped;
    result.rejected_out_of_bounds += cropped;
  }
  return result;
}

AddResult SemanticMesher::addOrientedPoints(std::uint32_t semantic_id, const OrientedCloud& cloud) {
  if (!cloud.view_dirs.empty() && cloud.view_dirs.size() != cloud.points.size()) {
    throw std::invalid_argument("addOrientedPoints: view_dirs must be empty or match points");
  }
  AddResult result;
  OrientedCloud batch;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    const Eigen::Vector3f dir = cloud.view_dirs.empty() ? Eigen::Vector3f::Zero() : cloud.view_dirs[i];
    if (!p.allFinite() || !dir.allFinite()) {
      ++result.rejected_non_finite;
      continue;
    }
    if (params_.bounds.has_value() && !params_.bounds->contains(p)) {
      ++result.rejected_out_of_bounds;
      continue;
    }
    const float n = dir.norm();
    batch.points.push_back(p);
    batch.view_dirs.push_back(n > 0.0f ? Eigen::Vector3f(dir / n) : Eigen::Vector3f::Zero());
  }
  result.accepted = batch.size();
  const auto semantic = findOrCreate(semantic_id);
  std::lock_guard lock(semantic->cloud_mutex);
  semantic->stats.rejected_non_finite += result.rejected_non_finite;
  semantic->stats.rejected_out_of_bounds += result.rejected_out_of_bounds;
  if (!batch.empty()) {
    const std::size_t cropped = appendLocked(*semantic, std::move(batch));
    result.accepted -= cropped;
    result.rejected_out_of_bounds += cropped;
  }
  return result;
}

RemeshReport SemanticMesher::remesh(std::uint32_t semantic_id) {
  RemeshReport report;
  const auto semantic = find(semantic_id);
  if (!semantic) {
    report.diagnostic = "unknown semantic " + std::to_string(semantic_id);
    return report;
  }
  std::lock_guard remesh_lock(semantic->remesh_mutex);

  OrientedCloud cloud;
  std::uint64_t cloud_version = 0;
  {
    std::lock_guard lock(semantic->cloud_mutex);
    cloud = semantic->cloud;  // a copy, so ingestion continues while we mesh
    cloud_version = semantic->stats.version;
    semantic->meshed_cloud_version = cloud_version;
  }

  MeshBuild build = buildMesh(cloud, params_.meshing);
  report.status = build.status;
  report.diagnostic = build.diagnostic;
  report.input_points = build.input_points;
  report.subsampled_points = build.subsampled_points;
  report.timings = build.timings;

  std::shared_ptr<const MeshOccluder> occluder;
  if (build.status == ReconstructionStatus::kOk) occluder = std::make_shared<const MeshOccluder>(build.mesh);
  const float tolerance =
      params_.mark_transfer_tolerance_m > 0.0f ? params_.mark_transfer_tolerance_m : params_.meshing.leaf_m;

  std::lock_guard lock(semantic->mesh_mutex);
  semantic->last_status = build.status;
  semantic->last_diagnostic = build.diagnostic;
  if (build.status != ReconstructionStatus::kOk) {
    report.faces = semantic->mesh.faces.size();
    report.holes = semantic->boundary.holes.size();
    return report;  // keep the previous mesh and its marks
  }
  // Transfer under the lock so marks made while we were meshing are not lost.
  FaceCoverage coverage = transferCoverage(semantic->mesh, semantic->coverage, build.mesh, tolerance);
  if (semantic->restored_marks) {
    const auto& [saved_mesh, saved_coverage] = *semantic->restored_marks;
    const FaceCoverage saved = transferCoverage(saved_mesh, saved_coverage, build.mesh, tolerance);
    for (std::size_t f = 0; f < coverage.size(); ++f) {
      coverage.inspected[f] = coverage.inspected[f] || saved.inspected[f];
      coverage.best_distance_m[f] = std::min(coverage.best_distance_m[f], saved.best_distance_m[f]);
    }
    semantic->restored_marks.reset();
  }
  report.transferred_inspected = coverage.inspectedCount();
  semantic->mesh = std::move(build.mesh);
  semantic->boundary = std::move(build.boundary);
  semantic->coverage = std::move(coverage);
  semantic->occluder = std::move(occluder);
  semantic->mesh_bounds = boundingBox(semantic->mesh.vertices);
  semantic->mesh_cloud_version = cloud_version;
  ++semantic->mesh_version;
  report.mesh_replaced = true;
  report.faces = semantic->mesh.faces.size();
  report.holes = semantic->boundary.holes.size();
  return report;
}

void SemanticMesher::restoreMarks(std::uint32_t semantic_id, Mesh mesh, FaceCoverage coverage) {
  if (coverage.size() != mesh.faces.size() || coverage.best_distance_m.size() != coverage.size())
    throw std::invalid_argument("restoreMarks: coverage has " + std::to_string(coverage.size()) + " faces, the mesh " +
                                std::to_string(mesh.faces.size()));
  const auto semantic = findOrCreate(semantic_id);
  std::lock_guard lock(semantic->mesh_mutex);
  semantic->restored_marks.emplace(std::move(mesh), std::move(coverage));
}

ViewMarkResult SemanticMesher::markCameraView(std::uint32_t semantic_id, const CameraView& view,
                                              const Occluder* external) {
  validate(view);
  const auto semantic = find(semantic_id);
  if (!semantic) return {};
  std::lock_guard lock(semantic->mesh_mutex);
  if (semantic->mesh.empty()) return {};
  // Cheap reject: the whole mesh is out of reach of this view.
  const float reach = std::min(params_.coverage.l_max_m, view.max_range_m);
  if (semantic->mesh_bounds.exteriorDistance(view.position) > reach) return {};
  return markView(semantic->mesh, view, params_.coverage, semantic->occluder.get(), external, semantic->coverage);
}

std::vector<std::pair<std::uint32_t, ViewMarkResult>> SemanticMesher::markCameraViewAll(const CameraView& view,
                                                                                       const Occluder* external) {
  std::vector<std::pair<std::uint32_t, ViewMarkResult>> results;
  for (std::uint32_t id : semanticIds()) results.emplace_back(id, markCameraView(id, view, external));
  return results;
}

std::optional<SemanticSnapshot> SemanticMesher::snapshot(std::uint32_t semantic_id) const {
  const auto semantic = find(semantic_id);
  if (!semantic) return std::nullopt;
  SemanticSnapshot snap;
  snap.semantic_id = semantic_id;
  {
    std::lock_guard lock(semantic->cloud_mutex);
    snap.cloud = semantic->stats;
  }
  std::lock_guard lock(semantic->mesh_mutex);
  snap.mesh_version = semantic->mesh_version;
  snap.cloud_version = semantic->mesh_cloud_version;
  snap.last_status = semantic->last_status;
  snap.last_diagnostic = semantic->last_diagnostic;
  snap.mesh = semantic->mesh;
  snap.boundary = semantic->boundary;
  snap.coverage = semantic->coverage;
  return snap;
}

OrientedCloud SemanticMesher::cloud(std::uint32_t semantic_id) const {
  const auto semantic = find(semantic_id);
  if (!semantic) return {};
  std::lock_guard lock(semantic->cloud_mutex);
  return semantic->cloud;
}

std::optional<CloudStats> SemanticMesher::cloudStats(std::uint32_t semantic_id) const {
  const auto semantic = find(semantic_id);
  if (!semantic) return std::nullopt;
  std::lock_guard lock(semantic->cloud_mutex);
  return semantic->stats;
}

std::vector<std::uint32_t> SemanticMesher::semanticIds() const {
  std::shared_lock lock(map_mutex_);
  std::vector<std::uint32_t> ids;
  for (const auto& [id, semantic] : semantics_) ids.push_back(id);
  return ids;
}

std::vector<std::uint32_t> SemanticMesher::dirtySemantics() const {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t id : semanticIds()) {
    const auto semantic = find(id);
    std::lock_guard lock(semantic->cloud_mutex);
    if (semantic->stats.version != semantic->meshed_cloud_version) ids.push_back(id);
  }
  return ids;
}

}  // namespace swap::meshing
