// The robot's pose estimate, as a SLAM or VIO front end gives it: the truth plus an error that
// drifts with the distance flown (position, and yaw whose error also bends the position as the
// robot flies on) and white noise on every estimate. swap's services see only the estimate: the
// simulator publishes the vehicle state, clouds and camera views in the estimate's frame and
// flies the paths they command in it; the metrics stay the truth's.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "sim/types.hpp"

namespace swap::sim {

struct OdometryErrorParams {
  double drift_percent = 0;           ///< [% of distance flown] position drift (its direction wanders)
  double yaw_drift_deg_per_100m = 0;  ///< [deg / 100 m] yaw drift, one sign per seed
  double position_noise_m = 0;        ///< [m] white noise on each estimate (1 sigma per axis)
  double yaw_noise_deg = 0;           ///< [deg] white noise on each estimate's yaw
  double wander_m = 50;               ///< [m] the drift's direction turns towards a new random one this often
  uint64_t seed = 1;

  bool any() const {
    return drift_percent > 0 || yaw_drift_deg_per_100m > 0 || position_noise_m > 0 || yaw_noise_deg > 0;
  }
  /// Throws core::ParamError naming the key in the sim config's `odometry` section.
  void validate() const;
};

/// estimate = error() * truth, for poses and world points alike.
class OdometryError {
 public:
  explicit OdometryError(OdometryErrorParams params);

  /// Advances the drift along the true motion to `true_position` (call every step).
  void advance(const Eigen::Vector3d& true_position);
  /// The drift (no white noise) at the last advance(): the one map-consistent transform.
  Eigen::Isometry3d drift() const;
  /// A pose as estimated: the drift and, for sample `k`, white noise.
  Pose4 estimate(const Pose4& truth, uint64_t k) const;
  /// A commanded pose in the estimate's frame, in the truth's (where the vehicle must fly).
  Pose4 toTruth(const Pose4& estimated) const;
  /// [m] the drift's position error, [rad] its yaw error, over [m] flown.
  double positionError() const { return offset_.norm(); }
  double yawError() const { return yaw_; }
  double distance() const { return distance_; }

 private:
  OdometryErrorParams params_;
  bool started_ = false;
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();  ///< true position at the last advance
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();
  double yaw_ = 0, yaw_sign_ = 1, distance_ = 0, next_turn_m_ = 0;
  uint64_t turns_ = 0;
};

}  // namespace swap::sim
