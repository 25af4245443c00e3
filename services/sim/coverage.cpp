#include "sim/coverage.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/params.hpp"

namespace swap::sim {

void CoverageParams::validate() const {
  // max_incidence_deg is the config's theta_i_max_deg; occlusion_epsilon_m is not in the config.
  core::ParamCheck()
      .range("max_element_area_m2", max_element_area_m2, {1e-4, 10})
      .range("theta_i_max_deg", max_incidence_deg, {1, 90})
      .range("occlusion_epsilon_m", occlusion_epsilon_m, {0, core::Range{}.max})
      .done();
}

void subdivideTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double max_area,
                       std::vector<std::array<Eigen::Vector3d, 3>>& out) {
  // Iterative to bound the stack on huge triangles.
  std::vector<std::array<Eigen::Vector3d, 3>> todo{{a, b, c}};
  while (!todo.empty()) {
    const auto t = todo.back();
    todo.pop_back();
    const double area = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
    if (area <= max_area) {
      out.push_back(t);
      continue;
    }
    // Longest edge i -> i+1; split at its midpoint, keeping the winding.
    int i = 0;
    double best = -1.0;
    for (int k = 0; k < 3; ++k) {
      const double len = (t[(k + 1) % 3] - t[k]).squaredNorm();
      if (len > best) {
        best = len;
        i = k;
      }
    }
    const Eigen::Vector3d& p = t[i];
    const Eigen::Vector3d& q = t[(i + 1) % 3];
    const Eigen::Vector3d& r = t[(i + 2) % 3];
    const Eigen::Vector3d m = 0.5 * (p + q);
    todo.push_back({p, m, r});
    todo.push_back({m, q, r});
  }
}

CoverageTracker::CoverageTracker(const World& world, const RayCaster& caster, const CameraModel& camera,
                                 CoverageParams params)
    : caster_(caster), camera_(camera), params_(params) {
  params_.validate();
  if (caster.soup().size() != world.soup.size())
    throw std::invalid_argument("CoverageTracker: the ray caster was not built from this world");
  cos_max_incidence_ = std::cos(params_.max_incidence_deg * M_PI / 180.0);
  std::vector<std::array<Eigen::Vector3d, 3>> pieces;
  const TriangleSoup& soup = world.soup;
  for (size_t t = 0; t < soup.size(); ++t) {
    const int32_t sem = soup.triangle_semantic[t];
    if (sem <= 0) continue;
    const Eigen::Vector3d n = soup.normal(t);
    if (n.isZero()) continue;
    pieces.clear();
    subdivideTriangle(soup.corner(t, 0), soup.corner(t, 1), soup.corner(t, 2), params_.max_element_area_m2, pieces);
    for (const auto& p : pieces) {
      SurfaceElement e;
      e.centre = (p[0] + p[1] + p[2]) / 3.0;
      e.normal = n;
      e.area_m2 = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
      e.semantic_id = sem;
      elements_.push_back(e);
      per_semantic_[sem].total_area_m2 += e.area_m2;
      total_area_ += e.area_m2;
    }
  }
  seen_.assign(elements_.size(), 0);
}

bool CoverageTracker::visible(const SurfaceElement& e, const Eigen::Isometry3d& camera_pose,
                              const Eigen::Isometry3d& inverse) const {
  const Eigen::Vector3d eye = camera_pose.translation();
  const Eigen::Vector3d to_camera = eye - e.centre;
  const double dist = to_camera.norm();
  if (!(dist > 0.0) || dist > camera_.lMax()) return false;
  // Strictly less than theta_I_max.
  if (!(to_camera.dot(e.normal) > cos_max_incidence_ * dist)) return false;
  const Eigen::Vector3d local = inverse * e.centre;
  if (!camera_.inFrustum(Eigen::Isometry3d::Identity(), local)) return false;
  const double free_length = dist - params_.occlusion_epsilon_m;
  if (free_length <= 0.0) return true;
  const Eigen::Vector3d dir = -to_camera / dist;
  return !caster_.occluded({eye.cast<float>(), dir.cast<float>(), static_cast<float>(free_length)});
}

bool CoverageTracker::isVisible(size_t i, const Eigen::Isometry3d& camera_pose) const {
  if (i >= elements_.size() || !camera_pose.matrix().allFinite()) return false;
  return visible(elements_[i], camera_pose, camera_pose.inverse());
}

std::vector<uint32_t> CoverageTracker::visibleElements(const Eigen::Isometry3d& camera_pose) const {
  std::vector<uint32_t> out;
  if (!camera_pose.matrix().allFinite()) return out;
  const Eigen::Isometry3d inverse = camera_pose.inverse();
  for (size_t i = 0; i < elements_.size(); ++i)
    if (visible(elements_[i], camera_pose, inverse)) out.push_back(static_cast<uint32_t>(i));
  return out;
}

size_t CoverageTracker::observe(const Eigen::Isometry3d& camera_pose) {
  size_t fresh = 0;
  for (uint32_t i : visibleElements(camera_pose)) {
    if (seen_[i]) continue;
    seen_[i] = 1;
    ++fresh;
    seen_area_ += elements_[i].area_m2;
    per_semantic_[elements_[i].semantic_id].seen_area_m2 += elements_[i].area_m2;
  }
  return fresh;
}

void CoverageTracker::reset() {
  seen_.assign(elements_.size(), 0);
  seen_area_ = 0.0;
  for (auto& [id, c] : per_semantic_) c.seen_area_m2 = 0.0;
}

std::vector<uint32_t> CoverageTracker::seenElements() const {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < seen_.size(); ++i)
    if (seen_[i]) out.push_back(static_cast<uint32_t>(i));
  return out;
}

void CoverageTracker::restoreSeen(const std::vector<uint32_t>& seen) {
  for (uint32_t i : seen)
    if (i >= elements_.size())
      throw std::invalid_argument("surface element " + std::to_string(i) + " does not exist (the world has " +
                                  std::to_string(elements_.size()) + ")");
  reset();
  for (uint32_t i : seen) {
    if (seen_[i]) continue;
    seen_[i] = 1;
    seen_area_ += elements_[i].area_m2;
    per_semantic_[elements_[i].semantic_id].seen_area_m2 += elements_[i].area_m2;
  }
}

// Clamped for the reason SemanticCoverage::fraction is.
double CoverageTracker::coveredFraction() const {
  return total_area_ > 0.0 ? std::min(1.0, seen_area_ / total_area_) : 0.0;
}

std::map<int32_t, SemanticCoverage> CoverageTracker::perSemantic() const { return per_semantic_; }

}  // namespace swap::sim
