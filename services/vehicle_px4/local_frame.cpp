#include "vehicle_px4/local_frame.hpp"

#include <cmath>

#include "px4/frames.hpp"
#include "px4/px4_types.hpp"

namespace swap::px4 {
namespace {

core::Quat yawRotation(double yaw) { return core::Quat(Eigen::AngleAxisd(yaw, core::Vec3::UnitZ())); }

}  // namespace

std::optional<WorldPose> LocalFrame::toWorld(const ::px4::common::VehicleOdometry_& o, double now_s, std::string& why) {
  const auto& p = o.position();
  const auto& q = o.q();
  const core::Vec3 p_ned(p[0], p[1], p[2]);
  const core::Quat q_ned(q[0], q[1], q[2], q[3]);  // Eigen's constructor takes w first, as PX4's q does
  if (o.pose_frame() != kFrameNed && o.pose_frame() != kFrameFrd) {
    why = "odometry pose frame " + std::to_string(o.pose_frame()) + " (neither NED nor FRD)";
    return std::nullopt;
  }
  if (!p_ned.allFinite() || !q_ned.coeffs().allFinite() || std::abs(q_ned.norm() - 1.0) > 0.01) {
    why = "odometry pose is invalid (NaN or not a unit quaternion)";
    return std::nullopt;
  }
  const core::Quat q_local = nedFrdToEnuFlu(q_ned);
  core::Vec3 v(o.velocity()[0], o.velocity()[1], o.velocity()[2]);
  if (!v.allFinite()) v.setZero();  // a pose without a velocity is still a pose
  const core::Vec3 v_local = o.velocity_frame() == kFrameBodyFrd ? core::Vec3(q_local * frdToFlu(v)) : nedToEnu(v);
  const core::Vec3 p_local = nedToEnu(p_ned);
  const double yaw_local = core::Pose{p_local, q_local}.yaw();
  if (reset_counter_ && *reset_counter_ != o.reset_counter() && last_) {
    // The estimate jumped, the vehicle did not: it is where it was, moved on by its velocity
    // (not after a long gap in the odometry, when that velocity says little).
    const double gap = now_s - last_s_;
    const core::Vec3 predicted = last_->position + (gap > 0 && gap < 0.5 ? gap : 0.0) * last_->velocity;
    yaw_ = core::wrapAngle(last_->yaw - yaw_local);
    offset_ = predicted - yawRotation(yaw_) * p_local;
    ++resets_;
  }
  reset_counter_ = o.reset_counter();
  WorldPose w;
  w.position = yawRotation(yaw_) * p_local + offset_;
  w.orientation = (yawRotation(yaw_) * q_local).normalized();
  w.velocity = yawRotation(yaw_) * v_local;
  w.yaw = core::wrapAngle(yaw_local + yaw_);
  last_ = w;
  last_s_ = now_s;
  return w;
}

core::Vec3 LocalFrame::positionToNed(const core::Vec3& world) const {
  return enuToNed(yawRotation(-yaw_) * (world - offset_));
}

core::Vec3 LocalFrame::velocityToNed(const core::Vec3& world) const { return enuToNed(yawRotation(-yaw_) * world); }

double LocalFrame::yawToNed(double world_yaw) const { return enuYawToNed(world_yaw - yaw_); }

}  // namespace swap::px4
