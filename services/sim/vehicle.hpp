// Kinematic vehicle that flies a path of waypoints under speed, acceleration and yaw-rate limits,
// counting collisions of its box with the world.
#pragma once

#include "sim/collision.hpp"
#include "sim/types.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace swap::sim {

/// Vehicle limits (defaults: a small multirotor like the paper's RMF-Owl).
struct VehicleParams {
  double max_speed_mps = 1.0;
  double max_acceleration_mps2 = 1.0;
  double max_yaw_rate_dps = 60.0;
  double yaw_tolerance_deg = 2.0;                  ///< final yaw counts as reached within this
  double gimbal_min_pitch_deg = 0.0;               ///< camera gimbal elevation range (> 0 looks up);
  double gimbal_max_pitch_deg = 0.0;               ///< min = max = 0: a fixed, level camera
  double gimbal_rate_dps = 120.0;                  ///< gimbal slew rate
  Eigen::Vector3d box_size{0.38, 0.38, 0.24};      ///< collision box, yaw aligned
  double collision_check_step_m = 0.05;            ///< longest motion between two collision checks
  /// Throws core::ParamError (a std::invalid_argument) naming the key in the sim config's `vehicle`
  /// section (the gimbal's two under gimbal_pitch_range_deg).
  void validate() const;
};

/// Vehicle state after a step.
struct VehicleState {
  double time_s = 0.0;
  Pose4 pose;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< world frame, m/s
  double yaw_rate = 0.0;                                ///< rad/s
  double camera_pitch = 0.0;                            ///< [rad] gimbal elevation, > 0 looks up
  uint64_t path_id = 0;
  size_t next_waypoint = 0;       ///< waypoint being approached; the waypoint count once arrived
  double progress = 1.0;          ///< travelled share of the active path length, [0, 1]
  bool arrived = true;            ///< at the last waypoint with its yaw (true when there is no path)
  double distance_flown_m = 0.0;
  uint32_t collisions = 0;        ///< number of times the box entered collision
  bool in_collision = false;
};

/// Point-mass vehicle moving exactly along the polyline of its path: speed follows a profile
/// limited by max speed, by braking distance to the end and to sharp corners (speed at a corner
/// <= v_max * cos(turn angle)), and per segment by how fast the yaw can reach the next waypoint's
/// yaw. Yaw turns at the rate limit towards the yaw of the next waypoint; the camera gimbal slews
/// the same way towards the waypoint's camera pitch.
class VehicleModel {
 public:
  /// `checker` may be null (no collision counting); it must outlive the model.
  VehicleModel(VehicleParams params, const Pose4& start, const CollisionChecker* checker = nullptr,
               double start_time_s = 0.0);

  /// Replaces the active path; the vehicle starts from where it is. The current speed is kept
  /// only if the new first segment continues in about the same direction (within 30 deg);
  /// otherwise the model stops instantly (a simplification). Throws on non-finite waypoints.
  /// `camera_pitches` (per waypoint, or empty for level) are clamped to the gimbal's range.
  void setPath(const std::vector<Pose4>& waypoints, uint64_t path_id = 0, const std::vector<double>& camera_pitches = {});
  /// Stops and hovers where it is.
  void hold();
  /// Puts the vehicle back into a saved state (a restored checkpoint), hovering with no path: as
  /// an autopilot holds when its commands stop. std::invalid_argument if the state is not finite.
  void restore(const VehicleState& saved);
  /// Advances by dt seconds.
  void step(double dt);
  /// Moves the vehicle to a pose without dynamics (trajectory replay); counts distance and collisions.
  void teleport(const Pose4& pose, double time_s, std::optional<double> camera_pitch = std::nullopt);

  const VehicleState& state() const { return state_; }
  const VehicleParams& params() const { return params_; }
  /// Total length of the active path (m).
  double pathLength() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }

 private:
  double speedLimitAt(double s, double dt) const;
  Eigen::Vector3d positionAt(double s) const;
  void moveTo(const Eigen::Vector3d& p, double yaw);
  void updateCollision(const Pose4& pose);

  VehicleParams params_;
  const CollisionChecker* checker_;
  VehicleState state_;
  std::vector<Pose4> path_;           ///< path_[0] is where the vehicle was when the path came
  std::vector<double> pitch_;         ///< camera pitch per path point
  std::vector<double> cumulative_;    ///< arc length at each path point
  std::vector<double> corner_speed_;  ///< speed limit at each path point
  std::vector<double> segment_speed_; ///< speed cap per segment (yaw feasibility)
  double s_ = 0.0;                    ///< arc length travelled on the path
  double speed_ = 0.0;
};

}  // namespace swap::sim
