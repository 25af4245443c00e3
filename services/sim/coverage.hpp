// Ground-truth inspection coverage: the share of semantic surface area seen by the camera within
// the quality limits (frustum, distance <= l_max, incidence < theta_I_max, not occluded).
#pragma once

#include "sim/camera.hpp"
#include "sim/ray_caster.hpp"
#include "sim/world.hpp"

#include <algorithm>
#include <map>
#include <vector>

namespace swap::sim {

/// Coverage metric parameters.
struct CoverageParams {
  double max_element_area_m2 = 0.05;  ///< semantic triangles are split until each piece is this small
  double max_incidence_deg = 45.0;    ///< theta_I_max: view ray vs outward normal, strictly less
  double occlusion_epsilon_m = 0.01;  ///< the occlusion ray stops this short of the element
  /// Throws core::ParamError (a std::invalid_argument) naming the key in the sim config's `coverage`
  /// section (max_incidence_deg is theta_i_max_deg there).
  void validate() const;
};

/// A small piece of a semantic surface.
struct SurfaceElement {
  Eigen::Vector3d centre;
  Eigen::Vector3d normal;  ///< unit, outward
  double area_m2 = 0.0;
  int32_t semantic_id = 0;
};

/// Coverage of one semantic.
struct SemanticCoverage {
  double total_area_m2 = 0.0;
  double seen_area_m2 = 0.0;
  /// Seen and total sum the same element areas in different orders, so a fully seen semantic can
  /// come out a few ulps above 1: clamped.
  double fraction() const { return total_area_m2 > 0.0 ? std::min(1.0, seen_area_m2 / total_area_m2) : 0.0; }
};

/// Accumulates which surface elements the camera has seen.
class CoverageTracker {
 public:
  /// The caster must be built from `world.soup` and outlive the tracker.
  CoverageTracker(const World& world, const RayCaster& caster, const CameraModel& camera, CoverageParams params = {});

  /// Indices of elements visible from a camera pose (world frame, camera looks along +x).
  std::vector<uint32_t> visibleElements(const Eigen::Isometry3d& camera_pose) const;
  /// True if element `i` is visible from the camera pose.
  bool isVisible(size_t i, const Eigen::Isometry3d& camera_pose) const;
  /// Marks the elements visible from the camera pose as seen; returns how many were newly seen.
  size_t observe(const Eigen::Isometry3d& camera_pose);
  /// Forgets everything seen.
  void reset();
  /// Indices of the elements seen so far, ascending.
  std::vector<uint32_t> seenElements() const;
  /// Replaces what was seen (a restored checkpoint); std::invalid_argument on an index out of range.
  void restoreSeen(const std::vector<uint32_t>& seen);

  /// Seen share of all semantic area, in [0, 1].
  double coveredFraction() const;
  /// Per semantic id.
  std::map<int32_t, SemanticCoverage> perSemantic() const;
  const std::vector<SurfaceElement>& elements() const { return elements_; }
  bool seen(size_t element) const { return seen_[element] != 0; }
  double totalArea() const { return total_area_; }
  double lMax() const { return camera_.lMax(); }

 private:
  bool visible(const SurfaceElement& e, const Eigen::Isometry3d& camera_pose, const Eigen::Isometry3d& inverse) const;

  const RayCaster& caster_;
  const CameraModel& camera_;
  CoverageParams params_;
  double cos_max_incidence_;
  std::vector<SurfaceElement> elements_;
  std::vector<uint8_t> seen_;
  std::map<int32_t, SemanticCoverage> per_semantic_;
  double total_area_ = 0.0;
  double seen_area_ = 0.0;
};

/// Splits triangle (a, b, c) at its longest edge until every piece has area <= max_area.
void subdivideTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double max_area,
                       std::vector<std::array<Eigen::Vector3d, 3>>& out);

}  // namespace swap::sim
