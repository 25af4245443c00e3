#include "sim/camera.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/params.hpp"

namespace swap::sim {

void CameraParams::validate() const {
  core::ParamCheck()
      .range("horizontal_fov_deg", horizontal_fov_deg, {1, 179})
      .range("vertical_fov_deg", vertical_fov_deg, {1, 179})
      .range("image_width_px", image_width_px, {1, 100000})
      .range("image_height_px", image_height_px, {1, 100000})
      .range("max_range_m", max_range_m, {0.1, 1000})
      .range("r_min_px_per_cm2", r_min_px_per_cm2, {0.001, 1e6})
      .range("rate_hz", rate_hz, {0.1, 100})
      .rule("mount", mount.matrix().allFinite(), "must be finite")
      .done();
}

CameraModel::CameraModel(CameraParams params) : params_(std::move(params)) {
  params_.validate();
  tan_half_h_ = std::tan(params_.horizontal_fov_deg * M_PI / 360.0);
  tan_half_v_ = std::tan(params_.vertical_fov_deg * M_PI / 360.0);
  const double pixels = static_cast<double>(params_.image_width_px) * params_.image_height_px;
  const double d = std::sqrt(pixels / (4.0 * tan_half_h_ * tan_half_v_ * 1e4 * params_.r_min_px_per_cm2));
  l_max_ = std::min(params_.max_range_m, d);
}

double CameraModel::resolutionAt(double distance_m) const {
  if (!(distance_m > 0.0)) return std::numeric_limits<double>::infinity();
  return (params_.image_width_px / (2.0 * distance_m * tan_half_h_)) *
         (params_.image_height_px / (2.0 * distance_m * tan_half_v_)) / 1e4;
}

bool CameraModel::inFrustum(const Eigen::Isometry3d& camera_pose, const Eigen::Vector3d& point_world) const {
  const Eigen::Vector3d p = camera_pose.inverse() * point_world;
  if (!(p.x() > 0.0)) return false;
  return std::abs(p.y()) <= p.x() * tan_half_h_ && std::abs(p.z()) <= p.x() * tan_half_v_;
}

}  // namespace swap::sim
