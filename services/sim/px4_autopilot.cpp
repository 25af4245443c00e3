#include "sim/px4_autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/params.hpp"
#include "px4/frames.hpp"

namespace swap::sim {
namespace {

using core::Vec3;

constexpr uint16_t kForceArm = 21196;  // VehicleCommand param2 that skips the arming checks

Vec3 finiteOr(const std::array<float, 3>& v, const Vec3& fallback) {
  const Vec3 out(v[0], v[1], v[2]);
  return out.allFinite() ? out : fallback;
}

Vec3 rotateZ(const Vec3& v, double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * v; }

Vec3 clampNorm(const Vec3& v, double max) {
  const double n = v.norm();
  return n > max && n > 0 ? Vec3(v * (max / n)) : v;
}

}  // namespace

void AutopilotParams::validate() const {
  const auto action = static_cast<int>(offboard_loss_action);
  core::ParamCheck()
      .range("offboard_loss_timeout_s", offboard_loss_timeout_s, {0, 60})
      .rule("offboard_loss_action", action == 0 || action == 1 || (action >= 3 && action <= 5),
            "emulated: position, altitude, return, land, hold")
      .range("disarm_landed_s", disarm_landed_s, {0, 20})
      .range("disarm_preflight_s", disarm_preflight_s, {0, 30})
      .above("xy_p", xy_p, 0, 10)
      .above("z_p", z_p, 0, 10)
      .above("xy_vel_p", xy_vel_p, 0, 20)
      .above("z_vel_p", z_vel_p, 0, 20)
      .above("max_speed_xy", max_speed_xy, 0, 30)
      .above("max_speed_up", max_speed_up, 0, 10)
      .above("max_speed_down", max_speed_down, 0, 10)
      .above("max_acc_xy", max_acc_xy, 0, 20)
      .above("max_acc_z", max_acc_z, 0, 20)
      .above("yaw_p", yaw_p, 0, 10)
      .range("max_yaw_rate_dps", max_yaw_rate_dps, {1, 1000})
      .above("land_speed", land_speed, 0, 5)
      .above("return_speed", return_speed, 0, 20)
      .range("gimbal_rate_dps", gimbal_rate_dps, {1, 1000})
      .rule("gimbal_pitch_range_deg", gimbal_min_pitch_deg <= gimbal_max_pitch_deg, "min must be <= max")
      .range("faults.odometry_fault_s", faults.odometry_fault_s, {0, 600})
      .done();
}

Autopilot::Autopilot(AutopilotParams params, const Vec3& home, double yaw, GroundFn ground)
    : params_(std::move(params)), interface_(px4::Interface::of(params_.release)), ground_(std::move(ground)),
      home_(home), p_(home), yaw_(yaw), hold_(home), hold_yaw_(yaw) {
  params_.validate();
  sp_.position({NAN, NAN, NAN});
}

void Autopilot::note(double t, std::string what) { events_.push_back({t, std::move(what)}); }

Vec3 Autopilot::toLocalNed(const Vec3& world) const { return px4::enuToNed(rotateZ(world - shift_, -shift_yaw_)); }
Vec3 Autopilot::fromLocalNed(const Vec3& local) const { return rotateZ(px4::nedToEnu(local), shift_yaw_) + shift_; }

bool Autopilot::offboardSignal(double t) const {
  // commander's offboardCheck: a recent OffboardControlMode asking for a loop swap's
  // emulation runs (position or velocity).
  return last_ocm_t_ >= 0 && t - last_ocm_t_ <= params_.offboard_loss_timeout_s && (ocm_position_ || ocm_velocity_);
}

void Autopilot::offboardMode(const ::px4::common::OffboardControlMode_& m, double t) {
  last_ocm_t_ = t;
  ocm_position_ = m.position();
  ocm_velocity_ = m.velocity();
}

void Autopilot::setpoint(const ::px4::common::TrajectorySetpoint_& m, double t) {
  if (released_) {
    if (setpoints_released_ == 0) note(t, "a setpoint arrived after PX4 left offboard");
    ++setpoints_released_;
    last_released_setpoint_s_ = std::max(last_released_setpoint_s_, t - released_t_);
  }
  sp_ = m;
  has_setpoint_ = true;
}

void Autopilot::release(double t) {
  if (!released_) released_t_ = t;
  released_ = true;
}

void Autopilot::enter(uint8_t nav_state, double t, const std::string& why) {
  if (nav_state == nav_) return;
  note(t, px4::navStateName(nav_) + " -> " + px4::navStateName(nav_state) + " (" + why + ")");
  nav_ = nav_state;
  hold_ = p_;
  hold_yaw_ = yaw_;
  if (nav_state == px4::kNavOffboard) ++offboard_entries_;
}

uint8_t Autopilot::setMode(const ::px4::common::VehicleCommand_& c, double t) {
  if ((static_cast<int>(c.param1()) & 1) == 0) return px4::kUnsupported;  // base-mode flags only: not emulated
  const int main = static_cast<int>(c.param2()), sub = static_cast<int>(c.param3());
  uint8_t target = 0;
  if (main == px4::kMainOffboard) {
    if (!offboardSignal(t)) {
      note(t, "offboard refused: no OffboardControlMode stream");
      return px4::kTemporarilyRejected;
    }
    target = px4::kNavOffboard;
    released_ = false;
  } else if (main == px4::kMainPosition) {
    target = px4::kNavPosition;
  } else if (main == px4::kMainAltitude) {
    target = px4::kNavAltitude;
  } else if (main == px4::kMainAuto && sub == px4::kAutoLoiter) {
    target = px4::kNavLoiter;
  } else if (main == px4::kMainAuto && sub == px4::kAutoLand) {
    target = px4::kNavLand;
  } else if (main == px4::kMainAuto && sub == px4::kAutoReturn) {
    target = px4::kNavReturn;
  } else {
    return px4::kUnsupported;
  }
  failsafe_ = false;
  intention_ = target;
  enter(target, t, "commanded");
  return px4::kAccepted;
}

uint8_t Autopilot::arm(const ::px4::common::VehicleCommand_& c, double t) {
  if (c.param1() < 0.5f) {  // disarm: on the ground, or forced
    if (!armed_) return px4::kAccepted;
    if (!landed_ && static_cast<int>(c.param2()) != kForceArm) return px4::kDenied;
    armed_ = false;
    note(t, "disarmed (commanded)");
    return px4::kAccepted;
  }
  if (armed_) return px4::kAccepted;
  if (static_cast<int>(c.param2()) != kForceArm) {
    if (params_.faults.deny_arming) {
      note(t, "arming denied: preflight checks fail");
      return px4::kDenied;
    }
    if (nav_ == px4::kNavOffboard && !offboardSignal(t)) return px4::kDenied;
    if (nav_ == px4::kNavLand || nav_ == px4::kNavReturn) return px4::kDenied;
  }
  armed_ = true;
  armed_since_ = landed_since_ = t;
  note(t, "armed in " + px4::navStateName(nav_));
  return px4::kAccepted;
}

std::optional<::px4::common::VehicleCommandAck_> Autopilot::command(const ::px4::common::VehicleCommand_& c, double t) {
  if ((c.target_system() != 0 && c.target_system() != params_.system_id) ||
      (c.target_component() != 0 && c.target_component() != params_.component_id)) {
    note(t, "dropped " + px4::commandName(c.command()) + " for system " + std::to_string(c.target_system()) + "/" +
                std::to_string(c.target_component()));
    return std::nullopt;
  }
  uint8_t result = px4::kUnsupported;
  switch (c.command()) {
    case px4::kCmdSetMode: result = setMode(c, t); break;
    case px4::kCmdArmDisarm: result = arm(c, t); break;
    case px4::kCmdLand:
    case px4::kCmdReturnToLaunch:
      result = armed_ ? px4::kAccepted : px4::kDenied;
      if (armed_) {
        intention_ = c.command() == px4::kCmdLand ? px4::kNavLand : px4::kNavReturn;
        enter(intention_, t, "commanded");
      }
      break;
    case px4::kCmdGimbalPitchYaw:
      if (!std::isfinite(c.param1())) {
        result = px4::kDenied;
        break;
      }
      gimbal_target_ = core::degToRad(
          std::clamp(static_cast<double>(c.param1()), params_.gimbal_min_pitch_deg, params_.gimbal_max_pitch_deg));
      result = px4::kAccepted;
      break;
    default: break;
  }
  Ack ack;
  ack.timestamp(static_cast<uint64_t>(t * 1e6));
  ack.command(c.command());
  ack.result(result);
  ack.target_system(c.source_system());
  ack.target_component(c.source_component());
  return ack;
}

::px4::common::MessageFormatResponse_ Autopilot::formatResponse(const ::px4::common::MessageFormatRequest_& r,
                                                                double t) const {
  ::px4::common::MessageFormatResponse_ out;
  out.timestamp(static_cast<uint64_t>(t * 1e6));
  out.protocol_version(1);
  out.topic_name(r.topic_name());
  std::string name(r.topic_name().data(), strnlen(r.topic_name().data(), r.topic_name().size()));
  out.success(false);
  for (const auto* topic : interface_.checkedTopics())
    if (topic->format_name == name) {
      out.success(true);
      out.message_hash(topic->format_hash);
    }
  if (name == interface_.format_request.format_name || name == interface_.format_response.format_name) {
    out.success(true);
    out.message_hash(name == interface_.format_request.format_name ? interface_.format_request.format_hash
                                                                  : interface_.format_response.format_hash);
  }
  return out;
}

void Autopilot::injectFaults(double now) {
  if (first_takeoff_ < 0) return;
  const double t = now - first_takeoff_;
  const auto& f = params_.faults;
  if (f.takeover_at_s >= 0 && t >= f.takeover_at_s && !took_over_) {
    took_over_ = true;
    if (nav_ == px4::kNavOffboard) release(now);
    intention_ = px4::kNavPosition;
    enter(px4::kNavPosition, now, "pilot takeover");
  }
  odometry_nan_ = f.odometry_nan_at_s >= 0 && t >= f.odometry_nan_at_s && t < f.odometry_nan_at_s + f.odometry_fault_s;
  odometry_stopped_ =
      f.odometry_stop_at_s >= 0 && t >= f.odometry_stop_at_s && t < f.odometry_stop_at_s + f.odometry_fault_s;
  if (f.ekf_reset_at_s >= 0 && t >= f.ekf_reset_at_s && !reset_done_) {
    reset_done_ = true;
    shift_ += f.ekf_reset_shift;
    shift_yaw_ = core::wrapAngle(shift_yaw_ + core::degToRad(f.ekf_reset_yaw_deg));
    ++reset_counter_;
    note(now, "EKF reset: local frame shifted");
  }
}

void Autopilot::commander(double t) {
  injectFaults(t);
  if (nav_ == px4::kNavOffboard && !offboardSignal(t)) {
    failsafe_ = true;
    release(t);
    ++failsafes_;
    failsafe_delays_.push_back(t - last_ocm_t_);
    const std::string why = "offboard lost: no OffboardControlMode for COM_OF_LOSS_T, COM_OBL_RC_ACT " +
                            px4::lossActionName(params_.offboard_loss_action);
    switch (params_.offboard_loss_action) {
      case px4::LossAction::kReturn: enter(px4::kNavReturn, t, why); break;
      case px4::LossAction::kLand: enter(px4::kNavLand, t, why); break;
      case px4::LossAction::kHold: enter(px4::kNavLoiter, t, why); break;
      case px4::LossAction::kAltitude: enter(px4::kNavAltitude, t, why); break;
      default: enter(px4::kNavPosition, t, why); break;
    }
  }
  if (armed_ && landed_) {
    const double limit = nav_ == px4::kNavLand ? params_.disarm_landed_s : params_.disarm_preflight_s;
    if (t - std::max(landed_since_, armed_since_) >= limit) {
      armed_ = false;
      note(t, "disarmed: landed for " + std::to_string(static_cast<int>(limit)) + " s");
      if (nav_ == px4::kNavLand || nav_ == px4::kNavReturn) enter(px4::kNavLoiter, t, "landed");
    }
  }
}

void Autopilot::track(const Vec3& p_sp, const Vec3& v_ff, const Vec3& a_ff, double dt) {
  // mc_pos_control: P on position to a velocity setpoint, P on velocity to an acceleration,
  // each with its feed-forward and PX4's limits.
  const Vec3 e = p_sp - p_;
  Vec3 v_sp(v_ff.x() + params_.xy_p * e.x(), v_ff.y() + params_.xy_p * e.y(), v_ff.z() + params_.z_p * e.z());
  const Vec3 v_xy = clampNorm(Vec3(v_sp.x(), v_sp.y(), 0), params_.max_speed_xy);
  v_sp = {v_xy.x(), v_xy.y(), std::clamp(v_sp.z(), -params_.max_speed_down, params_.max_speed_up)};
  const Vec3 dv = v_sp - v_;
  const Vec3 a_xy = clampNorm(Vec3(a_ff.x() + params_.xy_vel_p * dv.x(), a_ff.y() + params_.xy_vel_p * dv.y(), 0),
                              params_.max_acc_xy);
  const double a_z = std::clamp(a_ff.z() + params_.z_vel_p * dv.z(), -params_.max_acc_z, params_.max_acc_z);
  v_ += Vec3(a_xy.x(), a_xy.y(), a_z) * dt;
  p_ += v_ * dt;
}

void Autopilot::turn(double yaw_sp, double yawspeed_ff, double dt) {
  const double max = core::degToRad(params_.max_yaw_rate_dps);
  const double rate = std::clamp(params_.yaw_p * core::wrapAngle(yaw_sp - yaw_) + yawspeed_ff, -max, max);
  yaw_ = core::wrapAngle(yaw_ + rate * dt);
}

void Autopilot::fly(double dt, double t) {
  const double floor = ground_(p_);
  if (!armed_) {
    v_.setZero();
    return;
  }
  const Vec3 zero = Vec3::Zero();
  if (nav_ == px4::kNavOffboard && has_setpoint_) {
    // Setpoints are in the EKF's local NED frame; NaN means "not controlled".
    const Vec3 v_ff = rotateZ(px4::nedToEnu(finiteOr(sp_.velocity(), zero)), shift_yaw_);
    const Vec3 a_ff = rotateZ(px4::nedToEnu(finiteOr(sp_.acceleration(), zero)), shift_yaw_);
    const Vec3 local(sp_.position()[0], sp_.position()[1], sp_.position()[2]);
    const Vec3 p_sp = local.allFinite() ? fromLocalNed(local) : Vec3(p_ + v_ff * dt);
    track(p_sp, v_ff, a_ff, dt);
    const double yaw_sp = std::isfinite(sp_.yaw()) ? px4::nedYawToEnu(sp_.yaw()) + shift_yaw_ : yaw_;
    turn(yaw_sp, std::isfinite(sp_.yawspeed()) ? -sp_.yawspeed() : 0.0, dt);
  } else if (nav_ == px4::kNavLand) {
    track({hold_.x(), hold_.y(), p_.z()}, {0, 0, -params_.land_speed}, zero, dt);
    turn(hold_yaw_, 0, dt);
  } else if (nav_ == px4::kNavReturn) {
    const Vec3 to_home(home_.x() - p_.x(), home_.y() - p_.y(), 0);
    if (to_home.norm() < 0.3) enter(px4::kNavLand, t, "return: above home");
    const Vec3 v_ff = clampNorm(to_home, params_.return_speed);
    track(Vec3(p_.x(), p_.y(), hold_.z()) + v_ff * dt, v_ff, zero, dt);
    turn(hold_yaw_, 0, dt);
  } else {
    track(hold_, zero, zero, dt);  // position, altitude, hold, and what a takeover leaves: stay
    turn(hold_yaw_, 0, dt);
  }
  // The ground: the vehicle stands on it and does not slide while landed.
  if (p_.z() <= floor) {
    p_.z() = floor;
    v_.z() = std::max(0.0, v_.z());
  }
  if (landed_) {
    if (p_.z() > floor + 0.1) {
      landed_ = false;
      if (first_takeoff_ < 0) first_takeoff_ = t;
      note(t, "took off");
    } else {
      p_.x() = hold_.x(), p_.y() = hold_.y();
      v_.x() = v_.y() = 0;
    }
  } else if (p_.z() <= floor + 0.02 && std::abs(v_.z()) < 0.2) {
    landed_ = true;
    landed_since_ = t;
    hold_ = p_;
    note(t, "landed");
  }
}

void Autopilot::step(double dt, double t) {
  commander(t);
  fly(dt, t);
  const double max_turn = core::degToRad(params_.gimbal_rate_dps) * dt;
  gimbal_ += std::clamp(gimbal_target_ - gimbal_, -max_turn, max_turn);
}

std::optional<::px4::common::VehicleOdometry_> Autopilot::odometry(double t) const {
  if (odometry_stopped_) return std::nullopt;
  ::px4::common::VehicleOdometry_ o;
  o.timestamp(static_cast<uint64_t>(t * 1e6));
  o.timestamp_sample(o.timestamp());
  o.pose_frame(px4::kFrameNed);
  o.velocity_frame(px4::kFrameNed);
  const Vec3 p = toLocalNed(p_);
  const Vec3 v = px4::enuToNed(rotateZ(v_, -shift_yaw_));
  const core::Quat q = px4::enuFluToNedFrd(core::Quat(Eigen::AngleAxisd(yaw_ - shift_yaw_, Vec3::UnitZ())));
  o.position({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  o.q({static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
  o.velocity({static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())});
  o.angular_velocity({0.0f, 0.0f, 0.0f});
  o.position_variance({0.01f, 0.01f, 0.02f});
  o.orientation_variance({0.001f, 0.001f, 0.002f});
  o.velocity_variance({0.01f, 0.01f, 0.02f});
  o.reset_counter(reset_counter_);
  o.quality(100);
  if (odometry_nan_) {
    o.position({NAN, NAN, NAN});
    o.q({NAN, 0.0f, 0.0f, 0.0f});
    o.quality(-1);
  }
  return o;
}

px4::Status Autopilot::status(double t) const {
  px4::Status s;
  s.timestamp_us = static_cast<uint64_t>(t * 1e6);
  s.nav_state = nav_;
  s.user_intention = intention_;
  s.arming_state = armed_ ? px4::kArmed : px4::kDisarmed;
  s.failsafe = failsafe_;
  s.preflight_checks_pass = !params_.faults.deny_arming;
  s.system_id = params_.system_id;
  s.component_id = params_.component_id;
  return s;
}

}  // namespace swap::sim
