#include "sim/odometry.hpp"

#include <cmath>

#include "core/geometry.hpp"
#include "core/params.hpp"
#include "sim/lidar.hpp"  // hashedGaussian, hashedUniform

namespace swap::sim {

void OdometryErrorParams::validate() const {
  core::ParamCheck()
      .range("drift_percent", drift_percent, {0, 20})
      .range("yaw_drift_deg_per_100m", yaw_drift_deg_per_100m, {0, 90})
      .range("position_noise_m", position_noise_m, {0, 1})
      .range("yaw_noise_deg", yaw_noise_deg, {0, 10})
      .above("wander_m", wander_m, 0, 1e4)
      .done();
}

OdometryError::OdometryError(OdometryErrorParams params) : params_(params) {
  params_.validate();
  yaw_sign_ = hashedUniform(params_.seed, 7, 0) < 0.5 ? -1.0 : 1.0;
}

void OdometryError::advance(const Eigen::Vector3d& true_position) {
  if (!true_position.allFinite()) return;
  if (!started_) {
    started_ = true;
    last_ = true_position;
    return;
  }
  const Eigen::Vector3d step = true_position - last_;
  last_ = true_position;
  const double ds = step.norm();
  if (ds <= 0) return;
  distance_ += ds;
  // The drift's direction: random at first, then turned towards a new random one every wander_m.
  while (distance_ >= next_turn_m_) {
    const Eigen::Vector3d d(hashedGaussian(params_.seed, 8, 3 * turns_),
                            hashedGaussian(params_.seed, 8, 3 * turns_ + 1),
                            0.3 * hashedGaussian(params_.seed, 8, 3 * turns_ + 2));  // less vertical drift (a baro)
    if (turns_ == 0)
      direction_ = d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : direction_;
    else
      direction_ = (direction_ + 0.5 * (d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : direction_)).normalized();
    ++turns_;
    next_turn_m_ += params_.wander_m;
  }
  // A yaw error turns every step flown since it arose: the position's error grows with it.
  const double yaw_before = yaw_;
  yaw_ += yaw_sign_ * core::degToRad(params_.yaw_drift_deg_per_100m) * ds / 100.0;
  offset_ += Eigen::AngleAxisd(yaw_before, Eigen::Vector3d::UnitZ()) * step - step;
  offset_ += direction_ * (params_.drift_percent / 100.0 * ds);
}

Eigen::Isometry3d OdometryError::drift() const {
  // About the robot's true position: the estimate there is truth + offset, turned by the yaw error.
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(last_ + offset_);
  t.rotate(Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()));
  t.translate(-last_);
  return t;
}

Pose4 OdometryError::estimate(const Pose4& truth, uint64_t k) const {
  const Eigen::Vector3d p = drift() * truth.position();
  const Eigen::Vector3d noise(hashedGaussian(params_.seed, 9, 4 * k), hashedGaussian(params_.seed, 9, 4 * k + 1),
                              hashedGaussian(params_.seed, 9, 4 * k + 2));
  const Eigen::Vector3d q = p + params_.position_noise_m * noise;
  const double yaw =
      truth.yaw + yaw_ + core::degToRad(params_.yaw_noise_deg) * hashedGaussian(params_.seed, 9, 4 * k + 3);
  return {q.x(), q.y(), q.z(), core::wrapAngle(yaw)};
}

Pose4 OdometryError::toTruth(const Pose4& estimated) const {
  const Eigen::Vector3d p = drift().inverse() * estimated.position();
  return {p.x(), p.y(), p.z(), core::wrapAngle(estimated.yaw - yaw_)};
}

}  // namespace swap::sim
