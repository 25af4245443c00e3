#include "vehicle_px4/setpoint_follower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/params.hpp"

namespace swap::px4 {

void FollowerParams::validate() const {
  core::ParamCheck()
      .range("speed_mps", speed_mps, {0.05, 20})
      .range("max_speed_mps", max_speed_mps, {0.05, 20})
      .rule("max_speed_mps", max_speed_mps >= speed_mps, "must be >= speed_mps")
      .range("acceleration_mps2", acceleration_mps2, {0.05, 20})
      .range("yaw_rate_dps", yaw_rate_dps, {1, 720})
      .range("acceptance_radius_m", acceptance_radius_m, {0.05, 10})
      .range("yaw_tolerance_deg", yaw_tolerance_deg, {0.1, 90})
      .range("max_lead_m", max_lead_m, {0.1, 20})
      .done();
}

SetpointFollower::SetpointFollower(FollowerParams params) : params_(params) { params_.validate(); }

void SetpointFollower::follow(uint64_t path_id, const std::vector<FollowerWaypoint>& waypoints, double max_speed_mps,
                              const core::Vec3& from, double yaw) {
  for (const auto& w : waypoints)
    if (!w.position.allFinite() || !std::isfinite(w.yaw) || !std::isfinite(w.camera_pitch))
      throw std::invalid_argument("path " + std::to_string(path_id) + ": a waypoint is not finite");
  points_.assign(1, {from, yaw, waypoints.empty() ? hold_.camera_pitch : waypoints.front().camera_pitch});
  for (const auto& w : waypoints) {
    if ((w.position - points_.back().position).norm() < 1e-6 && points_.size() > 1) {
      points_.back().yaw = w.yaw;  // a duplicate only turns
      points_.back().camera_pitch = w.camera_pitch;
      continue;
    }
    points_.push_back(w);
  }
  const std::size_t n = points_.size();
  cumulative_.assign(n, 0.0);
  for (std::size_t i = 1; i < n; ++i)
    cumulative_[i] = cumulative_[i - 1] + (points_[i].position - points_[i - 1].position).norm();
  // At a corner the reference slows to v cos(turn), as a multirotor that must not cut it.
  cruise_ = std::min(max_speed_mps > 0 ? std::min(max_speed_mps, params_.speed_mps) : params_.speed_mps,
                     params_.max_speed_mps);
  corner_speed_.assign(n, cruise_);
  corner_speed_.back() = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const core::Vec3 a = points_[i].position - points_[i - 1].position, b = points_[i + 1].position - points_[i].position;
    const double c = a.norm() > 1e-9 && b.norm() > 1e-9 ? a.normalized().dot(b.normalized()) : 1.0;
    corner_speed_[i] = cruise_ * std::max(0.0, c);
  }
  // Along a segment the reference is slow enough for the yaw to reach the next waypoint's on the
  // way (80 % of the rate: room for PX4's lag), so each viewpoint is passed looking where it should.
  segment_speed_.assign(n, cruise_);
  const double yaw_rate = 0.8 * params_.yaw_rate_dps * M_PI / 180.0;
  for (std::size_t i = 1; i < n; ++i) {
    const double turn = std::abs(core::wrapAngle(points_[i].yaw - points_[i - 1].yaw));
    const double length = cumulative_[i] - cumulative_[i - 1];
    if (turn > 1e-9) segment_speed_[i] = std::min(cruise_, std::max(0.05, length * yaw_rate / turn));
  }
  path_id_ = path_id;
  s_ = speed_ = 0.0;
  yaw_ = yaw;
  next_ = n > 1 ? 1 : 0;
  active_ = true;
  arrived_ = false;
}

void SetpointFollower::hold(const core::Vec3& at, double yaw) {
  active_ = false;
  arrived_ = false;
  hold_.position = at;
  hold_.velocity = core::Vec3::Zero();
  hold_.yaw = yaw;
  speed_ = 0.0;
}

bool SetpointFollower::resume(const core::Vec3& from, double yaw) {
  if (active_ || arrived_ || next_ >= points_.size()) return false;
  const std::vector<FollowerWaypoint> rest(points_.begin() + static_cast<std::ptrdiff_t>(next_), points_.end());
  follow(path_id_, rest, cruise_, from, yaw);
  return true;
}

// The fastest the reference may go at arc length s: cruise, and able to brake to every corner
// and to the end within the acceleration limit.
double SetpointFollower::speedAt(double s) const {
  double v = cruise_;
  const auto reachable = [&](double limit, double ahead) {
    return std::sqrt(limit * limit + 2 * params_.acceleration_mps2 * ahead);
  };
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double ahead = cumulative_[i] - s;
    if (ahead < 0) continue;
    v = std::min(v, reachable(corner_speed_[i], ahead));
    v = std::min(v, reachable(segment_speed_[i], std::max(0.0, cumulative_[i - 1] - s)));  // on or before segment i
  }
  return v;
}

Setpoint SetpointFollower::step(double dt_s, const core::Vec3& vehicle, double vehicle_yaw) {
  if (!active_) {
    if (arrived_ && !points_.empty())
      return {points_.back().position, core::Vec3::Zero(), core::Vec3::Zero(), yaw_, points_.back().camera_pitch};
    return hold_;
  }
  const double length = cumulative_.back();
  // The reference waits for a vehicle that lags (PX4's position loop, a gust).
  std::size_t seg = 1;
  while (seg + 1 < points_.size() && cumulative_[seg] < s_) ++seg;
  const auto at = [&](double s, std::size_t i) {
    const double l = cumulative_[i] - cumulative_[i - 1];
    const double f = l > 1e-9 ? std::clamp((s - cumulative_[i - 1]) / l, 0.0, 1.0) : 1.0;
    return core::Vec3(points_[i - 1].position + f * (points_[i].position - points_[i - 1].position));
  };
  const bool waiting = points_.size() > 1 && (at(s_, seg) - vehicle).norm() > params_.max_lead_m;
  const double target = waiting ? 0.0 : speedAt(s_);
  const double previous_speed = speed_;
  speed_ = target > speed_ ? std::min(target, speed_ + params_.acceleration_mps2 * dt_s) : target;
  s_ = std::min(length, s_ + speed_ * dt_s);
  while (seg + 1 < points_.size() && cumulative_[seg] < s_) ++seg;
  Setpoint sp;
  sp.position = points_.size() > 1 ? at(s_, seg) : points_.front().position;
  if (points_.size() > 1 && s_ < length) {
    const core::Vec3 dir = points_[seg].position - points_[seg - 1].position;
    if (dir.norm() > 1e-9) {
      sp.velocity = dir.normalized() * speed_;
      if (dt_s > 0)
        sp.acceleration = dir.normalized() * std::clamp((speed_ - previous_speed) / dt_s, -params_.acceleration_mps2,
                                                        params_.acceleration_mps2);
    }
  }
  // Waypoints passed: the reference beyond them and the vehicle close, or already past them on
  // the way to the next one (PX4's position loop lags and may cut a corner wider than the radius:
  // waiting for a closeness that never comes would stall the path for good).
  const auto passed = [&](std::size_t i) {
    const core::Vec3 offset = vehicle - points_[i].position;
    if (offset.norm() <= params_.acceptance_radius_m) return true;
    if (i + 1 >= points_.size()) return false;
    const core::Vec3 out = points_[i + 1].position - points_[i].position;
    return out.norm() > 1e-9 && offset.dot(out) > 0;
  };
  while (next_ < points_.size() && s_ >= cumulative_[next_] - 1e-9 && passed(next_)) ++next_;
  // Yaw towards the waypoint ahead, at the rate limit.
  const std::size_t aim = std::min(std::max(next_, seg), points_.size() - 1);  // the reference's segment's end
  const double max_turn = params_.yaw_rate_dps * M_PI / 180.0 * dt_s;
  yaw_ = core::wrapAngle(yaw_ + std::clamp(core::wrapAngle(points_[aim].yaw - yaw_), -max_turn, max_turn));
  sp.yaw = yaw_;
  sp.camera_pitch = points_[aim].camera_pitch;
  if (next_ >= points_.size() &&
      std::abs(core::wrapAngle(vehicle_yaw - points_.back().yaw)) <= params_.yaw_tolerance_deg * M_PI / 180.0) {
    active_ = false;
    arrived_ = true;
    yaw_ = points_.back().yaw;
  }
  return sp;
}

double SetpointFollower::progress() const {
  if (arrived_ || cumulative_.empty() || cumulative_.back() <= 0) return 1.0;
  return std::clamp(s_ / cumulative_.back(), 0.0, 1.0);
}

}  // namespace swap::px4
