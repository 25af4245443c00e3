#include "sim/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/params.hpp"

namespace swap::sim {

void VehicleParams::validate() const {
  // The gimbal's elevation range is one key, [min, max]; yaw_tolerance_deg, box_size and
  // collision_check_step_m are not in the config and go by their field names.
  core::ParamCheck check;
  check.range("max_speed_mps", max_speed_mps, {0.01, 50})
      .range("max_acceleration_mps2", max_acceleration_mps2, {0.01, 50})
      .range("max_yaw_rate_dps", max_yaw_rate_dps, {1, 1000})
      .above("yaw_tolerance_deg", yaw_tolerance_deg, 0);
  for (int a = 0; a < 3; ++a) check.above("box_size", box_size[a], 0);
  check.above("collision_check_step_m", collision_check_step_m, 0)
      .range("gimbal_pitch_range_deg", gimbal_min_pitch_deg, {-90, 0})
      .range("gimbal_pitch_range_deg", gimbal_max_pitch_deg, {0, 90})
      .range("gimbal_rate_dps", gimbal_rate_dps, {1, 1000})
      .done();
}

VehicleModel::VehicleModel(VehicleParams params, const Pose4& start, const CollisionChecker* checker,
                           double start_time_s)
    : params_(std::move(params)), checker_(checker) {
  params_.validate();
  if (!start.position().allFinite() || !std::isfinite(start.yaw) || !std::isfinite(start_time_s))
    throw std::invalid_argument("VehicleModel: start pose or time is not finite");
  state_.time_s = start_time_s;
  state_.pose = start;
  state_.pose.yaw = wrapAngle(start.yaw);
  updateCollision(state_.pose);
  // Starting inside geometry is an event too, so a bad start shows in the metrics.
}

void VehicleModel::setPath(const std::vector<Pose4>& waypoints, uint64_t path_id,
                           const std::vector<double>& camera_pitches) {
  for (const auto& w : waypoints)
    if (!w.position().allFinite() || !std::isfinite(w.yaw))
      throw std::invalid_argument("VehicleModel::setPath: waypoint is not finite");
  if (!camera_pitches.empty() && camera_pitches.size() != waypoints.size())
    throw std::invalid_argument("VehicleModel::setPath: one camera pitch per waypoint (or none)");
  for (double p : camera_pitches)
    if (!std::isfinite(p)) throw std::invalid_argument("VehicleModel::setPath: camera pitch is not finite");
  const double lo = params_.gimbal_min_pitch_deg * M_PI / 180.0, hi = params_.gimbal_max_pitch_deg * M_PI / 180.0;
  const Eigen::Vector3d old_dir = state_.velocity.norm() > 1e-9 ? Eigen::Vector3d(state_.velocity.normalized())
                                                                : Eigen::Vector3d::Zero();
  path_.clear();
  pitch_.clear();
  path_.push_back(state_.pose);
  pitch_.push_back(state_.camera_pitch);
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const auto& w = waypoints[i];
    const double pitch = camera_pitches.empty() ? 0.0 : std::clamp(camera_pitches[i], lo, hi);
    // Consecutive duplicates only add zero-length segments; keep the later yaw and pitch.
    if ((w.position() - path_.back().position()).norm() < 1e-9 && path_.size() > 1) {
      path_.back().yaw = w.yaw;
      pitch_.back() = pitch;
      continue;
    }
    path_.push_back(w);
    pitch_.push_back(pitch);
  }
  state_.path_id = path_id;
  state_.next_waypoint = 0;
  s_ = 0.0;

  const size_t n = path_.size();
  cumulative_.assign(n, 0.0);
  for (size_t i = 1; i < n; ++i) cumulative_[i] = cumulative_[i - 1] + (path_[i].position() - path_[i - 1].position()).norm();
  corner_speed_.assign(n, params_.max_speed_mps);
  corner_speed_.back() = 0.0;
  for (size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector3d a = path_[i].position() - path_[i - 1].position();
    const Eigen::Vector3d b = path_[i + 1].position() - path_[i].position();
    if (a.norm() < 1e-9 || b.norm() < 1e-9) {
      corner_speed_[i] = 0.0;
      continue;
    }
    corner_speed_[i] = params_.max_speed_mps * std::max(0.0, a.normalized().dot(b.normalized()));
  }
  // Per segment: fly slowly enough that the yaw can turn to the next waypoint's yaw on the way.
  const double yaw_rate = params_.max_yaw_rate_dps * M_PI / 180.0;
  segment_speed_.assign(n > 0 ? n - 1 : 0, params_.max_speed_mps);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double dyaw = std::abs(wrapAngle(path_[i + 1].yaw - path_[i].yaw));
    const double len = cumulative_[i + 1] - cumulative_[i];
    if (dyaw > 1e-9) segment_speed_[i] = std::min(params_.max_speed_mps, std::max(0.05, len * yaw_rate / dyaw));
  }
  if (n >= 2) {
    const Eigen::Vector3d first = path_[1].position() - path_[0].position();
    const bool same_direction = first.norm() > 1e-9 && old_dir.dot(first.normalized()) > std::cos(M_PI / 6.0);
    if (!same_direction) speed_ = 0.0;
    speed_ = std::min(speed_, segment_speed_[0]);
  } else {
    speed_ = 0.0;
  }
  state_.arrived = n < 2;
  state_.progress = pathLength() > 0.0 ? 0.0 : 1.0;
}

void VehicleModel::restore(const VehicleState& saved) {
  if (!saved.pose.position().allFinite() || !std::isfinite(saved.pose.yaw) || !std::isfinite(saved.time_s) ||
      !std::isfinite(saved.camera_pitch) || !std::isfinite(saved.distance_flown_m))
    throw std::invalid_argument("VehicleModel: saved state is not finite");
  state_ = saved;
  state_.pose.yaw = wrapAngle(saved.pose.yaw);
  state_.path_id = 0;
  hold();
  updateCollision(state_.pose);
}

void VehicleModel::hold() {
  path_.clear();
  pitch_.clear();
  cumulative_.clear();
  corner_speed_.clear();
  segment_speed_.clear();
  speed_ = 0.0;
  s_ = 0.0;
  state_.velocity.setZero();
  state_.yaw_rate = 0.0;
  state_.arrived = true;
  state_.progress = 1.0;
  state_.next_waypoint = 0;
}

double VehicleModel::speedLimitAt(double s, double dt) const {
  const double a = params_.max_acceleration_mps2;
  // Highest speed from which stepping at dt while braking at a reaches v_end within dist:
  // dist ~ (v^2 - v_end^2) / 2a + v dt / 2 (the discrete profile, which keeps braking within a).
  const double half = 0.5 * a * dt;
  auto brake = [&](double v_end, double dist) { return -half + std::sqrt(half * half + v_end * v_end + 2.0 * a * dist); };
  double limit = params_.max_speed_mps;
  // Current segment.
  size_t seg = 0;
  while (seg + 1 < cumulative_.size() - 1 && cumulative_[seg + 1] <= s) ++seg;
  limit = std::min(limit, segment_speed_[seg]);
  // Upcoming corners and segment caps, reachable by braking at a.
  for (size_t i = seg + 1; i < cumulative_.size(); ++i) {
    const double dist = std::max(0.0, cumulative_[i] - s);
    if (brake(0.0, dist) >= params_.max_speed_mps) break;  // farther points cannot constrain us
    limit = std::min(limit, brake(corner_speed_[i], dist));
    if (i < segment_speed_.size()) limit = std::min(limit, brake(segment_speed_[i], dist));
  }
  return limit;
}

Eigen::Vector3d VehicleModel::positionAt(double s) const {
  for (size_t i = 1; i < cumulative_.size(); ++i) {
    if (s <= cumulative_[i] || i + 1 == cumulative_.size()) {
      const double len = cumulative_[i] - cumulative_[i - 1];
      const double f = len > 0.0 ? std::clamp((s - cumulative_[i - 1]) / len, 0.0, 1.0) : 1.0;
      return path_[i - 1].position() + f * (path_[i].position() - path_[i - 1].position());
    }
  }
  return path_.empty() ? state_.pose.position() : path_.back().position();
}

void VehicleModel::updateCollision(const Pose4& pose) {
  if (!checker_) return;
  const bool now = checker_->collides(pose);
  if (now && !state_.in_collision) ++state_.collisions;
  state_.in_collision = now;
}

void VehicleModel::moveTo(const Eigen::Vector3d& p, double yaw) {
  const Eigen::Vector3d from = state_.pose.position();
  const double dist = (p - from).norm();
  state_.distance_flown_m += dist;
  const double from_yaw = state_.pose.yaw;
  const double dyaw = wrapAngle(yaw - from_yaw);
  // Check the box along the motion so thin walls are not skipped over.
  const int sub = std::max(1, static_cast<int>(std::ceil(dist / params_.collision_check_step_m)));
  for (int k = 1; k <= sub; ++k) {
    const double f = static_cast<double>(k) / sub;
    updateCollision(Pose4::fromPositionYaw(from + f * (p - from), wrapAngle(from_yaw + f * dyaw)));
  }
  state_.pose = Pose4::fromPositionYaw(p, wrapAngle(yaw));
}

void VehicleModel::step(double dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) throw std::invalid_argument("VehicleModel::step: dt must be > 0");
  state_.time_s += dt;
  const Eigen::Vector3d before = state_.pose.position();
  const double yaw_before = state_.pose.yaw;
  if (path_.size() < 2) {
    state_.velocity.setZero();
    state_.yaw_rate = 0.0;
    state_.arrived = true;
    return;
  }
  const double total = pathLength();
  // Speed: accelerate towards the limit, never above it.
  const double limit = speedLimitAt(s_, dt);
  speed_ = std::min(speed_ + params_.max_acceleration_mps2 * dt, limit);
  double ds = speed_ * dt;
  // The discrete braking profile ends with a step that would overshoot: finish exactly.
  if (total - s_ <= ds) ds = total - s_;
  s_ = std::min(total, s_ + ds);
  // The waypoint being approached (path_[0] is where the vehicle was when the path came).
  size_t target = 1;
  while (target + 1 < path_.size() && cumulative_[target] <= s_) ++target;

  // Yaw: rate-limited turn towards the yaw of the waypoint being approached.
  const double yaw_rate = params_.max_yaw_rate_dps * M_PI / 180.0;
  const double err = wrapAngle(path_[target].yaw - yaw_before);
  const double turn = std::clamp(err, -yaw_rate * dt, yaw_rate * dt);
  moveTo(positionAt(s_), yaw_before + turn);
  const double gimbal_step = params_.gimbal_rate_dps * M_PI / 180.0 * dt;
  state_.camera_pitch += std::clamp(pitch_[target] - state_.camera_pitch, -gimbal_step, gimbal_step);

  state_.velocity = (state_.pose.position() - before) / dt;
  state_.yaw_rate = wrapAngle(state_.pose.yaw - yaw_before) / dt;
  state_.progress = total > 0.0 ? s_ / total : 1.0;
  state_.next_waypoint = target - 1;
  const bool at_end = s_ >= total;
  if (at_end) speed_ = 0.0;
  const double final_err = std::abs(wrapAngle(path_.back().yaw - state_.pose.yaw));
  const double pitch_err = std::abs(pitch_.back() - state_.camera_pitch);
  if (at_end && final_err <= params_.yaw_tolerance_deg * M_PI / 180.0 && pitch_err <= params_.yaw_tolerance_deg * M_PI / 180.0) {
    state_.arrived = true;
    state_.next_waypoint = path_.size() - 1;
  }
}

void VehicleModel::teleport(const Pose4& pose, double time_s, std::optional<double> camera_pitch) {
  if (!pose.position().allFinite() || !std::isfinite(pose.yaw) || !std::isfinite(time_s) ||
      (camera_pitch && !std::isfinite(*camera_pitch)))
    throw std::invalid_argument("VehicleModel::teleport: pose, time or pitch is not finite");
  if (camera_pitch) {
    state_.camera_pitch =
        std::clamp(*camera_pitch, params_.gimbal_min_pitch_deg * M_PI / 180.0, params_.gimbal_max_pitch_deg * M_PI / 180.0);
  }
  const double dt = time_s - state_.time_s;
  const Eigen::Vector3d before = state_.pose.position();
  const double yaw_before = state_.pose.yaw;
  moveTo(pose.position(), pose.yaw);
  if (dt > 0.0) {
    state_.velocity = (state_.pose.position() - before) / dt;
    state_.yaw_rate = wrapAngle(state_.pose.yaw - yaw_before) / dt;
  }
  state_.time_s = time_s;
}

}  // namespace swap::sim
