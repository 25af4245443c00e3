// Camera coverage: which faces a camera view inspects (paper III-A / problem statement).
#pragma once

#include "meshing/mesh.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace swap::meshing {

/// A camera frame: pose and field of view. Camera frame axes: x forward (optical axis), y left,
/// z up, the usual body convention, so a level camera with yaw psi looks along (cos psi, sin psi, 0).
struct CameraView {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();  ///< camera -> world
  float hfov_rad = 0.0f;     ///< full horizontal field of view
  float vfov_rad = 0.0f;     ///< full vertical field of view
  float max_range_m = 0.0f;  ///< sensor range; the effective limit is min(max_range_m, l_max_m)

  /// View from yaw (about world z) and pitch (positive looks down), the common gimbal model.
  static CameraView fromYawPitch(const Eigen::Vector3f& position, float yaw_rad, float pitch_rad, float hfov_rad,
                                 float vfov_rad, float max_range_m);
};

/// Throws std::invalid_argument naming the field for non-finite pose, fov outside (0, pi) or range <= 0.
void validate(const CameraView& view);

/// Inspection quality limits.
struct CoverageParams {
  float l_max_m = 7.0f;                     ///< max viewing distance for the required resolution r_min
  float theta_i_max_rad = 0.785398163f;     ///< 45 deg: max angle between view ray and outward normal
  /// External occluders are asked about the segment camera -> (centroid pulled this far toward the
  /// camera), so a volumetric map does not report the semantic's own surface voxels as blocking.
  float external_occluder_margin_m = 0.3f;
  /// Hits of the mesh's own faces closer than this to the face centroid do not occlude it.
  float self_occlusion_tolerance_m = 1e-3f;
};

/// Throws core::ParamError (a std::invalid_argument) naming the key, as in the meshing config's
/// `coverage` section where it has one.
void validate(const CoverageParams& params);

/// Plug-in line-of-sight test; the DDS node adapts the volumetric map replica to it.
class Occluder {
 public:
  virtual ~Occluder() = default;
  /// True when something blocks the open segment from -> to.
  virtual bool blocked(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const = 0;
};

/// Occluder from a callable, e.g. a lambda over a map replica.
class CallbackOccluder final : public Occluder {
 public:
  using Fn = std::function<bool(const Eigen::Vector3f&, const Eigen::Vector3f&)>;
  explicit CallbackOccluder(Fn fn);
  bool blocked(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const override { return fn_(from, to); }

 private:
  Fn fn_;
};

/// Segment-vs-triangle occlusion against a mesh (bounding volume hierarchy, built once).
class MeshOccluder final : public Occluder {
 public:
  explicit MeshOccluder(const Mesh& mesh);
  ~MeshOccluder() override;
  MeshOccluder(MeshOccluder&&) noexcept;
  MeshOccluder& operator=(MeshOccluder&&) noexcept;

  /// True when a face blocks the segment strictly before `to` (ends within 1e-4 of length ignored).
  bool blocked(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const override;
  /// Same, ignoring face `ignored_face` and hits within `end_tolerance_m` of `to`.
  bool blockedIgnoring(const Eigen::Vector3f& from, const Eigen::Vector3f& to, std::int64_t ignored_face,
                       float end_tolerance_m) const;
  std::size_t faceCount() const;

 private:
  struct Bvh;
  std::unique_ptr<Bvh> bvh_;
};

/// Per-face inspection state, parallel to Mesh::faces.
struct FaceCoverage {
  std::vector<std::uint8_t> inspected;  ///< 1 once some view met all quality limits
  std::vector<float> best_distance_m;   ///< closest qualifying view distance; +inf when never inspected

  /// Resets to n uninspected faces.
  void reset(std::size_t n);
  std::size_t size() const { return inspected.size(); }
  std::size_t inspectedCount() const;
  /// Inspected share of the mesh surface area in [0, 1] (0 for an empty mesh).
  double inspectedAreaFraction(const Mesh& mesh) const;
};

/// Why a face is or is not inspected by a view (checks in this order, cheapest first).
enum class FaceVisibility { kInspected, kBehindCamera, kOutsideFrustum, kTooFar, kGrazingAngle, kBackFacing, kOccluded };

/// Short stable name, e.g. "occluded".
const char* toString(FaceVisibility visibility);

/// Evaluates one face against one view. self_occluder / external may be null.
FaceVisibility evaluateFace(const Mesh& mesh, std::size_t face, const CameraView& view, const CoverageParams& params,
                            const MeshOccluder* self_occluder, const Occluder* external);

/// Counts from marking one view.
struct ViewMarkResult {
  std::size_t inspected_in_view = 0;  ///< faces meeting every limit in this view
  std::size_t newly_inspected = 0;    ///< of those, not inspected before
  std::size_t improved_distance = 0;  ///< already inspected, now from closer
  std::size_t occluded = 0;           ///< passed geometry checks but blocked
};

/// Marks the faces a view inspects, keeping the closest qualifying distance per face.
ViewMarkResult markView(const Mesh& mesh, const CameraView& view, const CoverageParams& params,
                        const MeshOccluder* self_occluder, const Occluder* external, FaceCoverage& coverage);

/// Carries inspection marks across a re-mesh by geometry: points spread over each new face take
/// the state (inspected or not) of the nearest old face (point-to-triangle) within tolerance_m
/// whose normal is within acos(min_normal_dot) of the new face's; the face is inspected when most
/// of its area is (centroid weighted 2, three points towards the vertices 1 each, 3 of 5 needed),
/// with the closest distance among those. Faces over no old surface start uninspected.
FaceCoverage transferCoverage(const Mesh& old_mesh, const FaceCoverage& old_coverage, const Mesh& new_mesh,
                              float tolerance_m, float min_normal_dot = 0.5f);

}  // namespace swap::meshing
