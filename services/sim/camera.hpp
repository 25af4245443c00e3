// Pinhole camera model: frustum and the inspection distance l_max derived from r_min.
#pragma once

#include <Eigen/Geometry>

namespace swap::sim {

/// Camera parameters (defaults: paper simulation profile; image size is our choice).
struct CameraParams {
  double horizontal_fov_deg = 120.0;
  double vertical_fov_deg = 90.0;
  int image_width_px = 1280;
  int image_height_px = 960;
  double max_range_m = 7.0;
  double r_min_px_per_cm2 = 20.67;  ///< minimum resolution for a surface to count as inspected
  double rate_hz = 5.0;             ///< frames per second (used by the caller's scheduler)
  /// Camera pose in the body frame; the camera looks along its +x, y left, z up.
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();

  /// Throws core::ParamError (a std::invalid_argument) naming the key in the sim config's `camera`
  /// section.
  void validate() const;
};

/// Camera geometry. Resolution on a fronto-parallel surface at distance d (metres):
///   r(d) = (W / (2 d tan(hfov/2))) * (H / (2 d tan(vfov/2))) / 1e4   [px/cm^2]
/// and l_max = min(max_range, sqrt(W H / (4 tan(hfov/2) tan(vfov/2) 1e4 r_min))).
class CameraModel {
 public:
  explicit CameraModel(CameraParams params);

  /// Pixels per cm^2 on a fronto-parallel surface at distance d (m).
  double resolutionAt(double distance_m) const;
  /// Largest distance at which the resolution is still >= r_min, capped by max_range.
  double lMax() const { return l_max_; }
  /// Camera pose in the world for a body pose and a gimbal elevation (> 0 looks up).
  Eigen::Isometry3d cameraPose(const Eigen::Isometry3d& body_pose, double pitch = 0.0) const {
    return body_pose * params_.mount * Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY());
  }
  /// True if the world point lies inside the (infinite) pyramid of view in front of the camera.
  bool inFrustum(const Eigen::Isometry3d& camera_pose, const Eigen::Vector3d& point_world) const;
  const CameraParams& params() const { return params_; }

 private:
  CameraParams params_;
  double tan_half_h_;
  double tan_half_v_;
  double l_max_;
};

}  // namespace swap::sim
