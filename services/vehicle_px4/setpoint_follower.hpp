#pragma once
// Turns swap's path commands into the continuous setpoint stream PX4's offboard mode needs: a
// reference point moves along the path's polyline at a speed limited by the configured speed,
// by braking before corners and the end, and by how far the vehicle lags behind it; the position
// setpoint is that point, the velocity feed-forward its motion, the yaw turns towards the next
// waypoint's yaw at a limited rate, and the camera pitch is the next waypoint's. A waypoint is
// passed when the reference is past it and the vehicle within acceptance radius; the path is
// done when the vehicle is at its last waypoint with its yaw.
//
// Everything here is in swap's world frame (ENU); the bridge converts to NED.

#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry.hpp"

namespace swap::px4 {

struct FollowerParams {
  double speed_mps = 1.0;            ///< cruise speed (a path command's max_speed caps it further)
  double max_speed_mps = 2.0;        ///< no setpoint moves faster, whatever the path asks
  double acceleration_mps2 = 1.0;
  double yaw_rate_dps = 60.0;
  double acceptance_radius_m = 0.3;  ///< a waypoint is reached within this
  double yaw_tolerance_deg = 5.0;    ///< the last waypoint's yaw counts as reached within this
  double max_lead_m = 1.0;           ///< the reference waits while the vehicle is this far behind it
  void validate() const;
};

struct FollowerWaypoint {
  core::Vec3 position;
  double yaw = 0.0;           ///< [rad] ENU heading
  double camera_pitch = 0.0;  ///< [rad] > 0 looks up
};

/// One setpoint of the stream.
struct Setpoint {
  core::Vec3 position;
  core::Vec3 velocity = core::Vec3::Zero();      ///< feed-forward
  core::Vec3 acceleration = core::Vec3::Zero();  ///< feed-forward (speeding up, braking)
  double yaw = 0.0;
  double camera_pitch = 0.0;
};

class SetpointFollower {
 public:
  explicit SetpointFollower(FollowerParams params);

  /// Flies `waypoints` from where the vehicle is (`from`, `yaw`), replacing any path. `max_speed`
  /// 0 means the configured speed. Throws std::invalid_argument on a non-finite waypoint.
  void follow(uint64_t path_id, const std::vector<FollowerWaypoint>& waypoints, double max_speed_mps,
              const core::Vec3& from, double yaw);
  /// Holds the reference where the vehicle is now (commanded hold, a failsafe).
  void hold(const core::Vec3& at, double yaw);
  /// Goes on with the held path's waypoints not yet passed, from where the vehicle is; false
  /// when there is none.
  bool resume(const core::Vec3& from, double yaw);
  /// The next setpoint, `dt_s` after the last, with the vehicle at `vehicle`.
  Setpoint step(double dt_s, const core::Vec3& vehicle, double vehicle_yaw);

  uint64_t pathId() const { return path_id_; }
  bool active() const { return active_; }
  bool arrived() const { return arrived_; }
  bool holding() const { return !active_ && !arrived_; }
  /// Index of the waypoint being approached (the count once arrived).
  std::size_t nextWaypoint() const { return next_; }
  /// Travelled share of the path length, [0, 1].
  double progress() const;

 private:
  double speedAt(double s) const;

  FollowerParams params_;
  uint64_t path_id_ = 0;
  std::vector<FollowerWaypoint> points_;  // points_[0]: where the vehicle was when the path came
  std::vector<double> cumulative_;        // arc length at each point
  std::vector<double> corner_speed_;      // speed limit at each point
  std::vector<double> segment_speed_;     // speed limit on the segment ending at each point (its turn)
  double cruise_ = 1.0;
  double s_ = 0.0, speed_ = 0.0;          // the reference's arc length and speed
  double yaw_ = 0.0;                      // the yaw setpoint
  std::size_t next_ = 0;
  bool active_ = false, arrived_ = true;
  Setpoint hold_;
};

}  // namespace swap::px4
