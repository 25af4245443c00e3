#pragma once
// The bridge's decisions, apart from DDS: when swap flies the vehicle through PX4's offboard
// mode and when it must not. Fed PX4's status and odometry, its acks, swap's path commands and
// mission events; ticked at the stream rate, it says what to send (OffboardControlMode,
// TrajectorySetpoint in swap's world, a VehicleCommand, the gimbal's pitch) and what to report.
//
//   waiting ----> idle --path--> engaging --offboard, armed--> flying --mission end--> handed over
//                  ^                |  (stream first, then        |  \ PX4 left offboard,
//                  |  refused, or   |   DO_SET_MODE, then ARM)    |    disarmed
//                  +--- a failure --+                             v
//                                                              suspended --operator resume + path--> engaging
//
// Rules: OffboardControlMode and setpoints stream before the switch to offboard and only while
// swap has control; once PX4 leaves offboard by itself (a pilot takeover, a failsafe) nothing
// more is sent, and control comes back only after an operator's start or resume and a new path.
// A bridge that finds PX4 armed when it starts (it was restarted mid-flight) starts suspended.
// Stale or invalid odometry, a setpoint outside the safety limits, or a vehicle outside the
// geofence hold the vehicle where it is and are reported.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "px4/px4_types.hpp"
#include "vehicle_px4/command_sender.hpp"
#include "vehicle_px4/safety_limits.hpp"
#include "vehicle_px4/setpoint_follower.hpp"

namespace swap::px4 {

enum class MissionEnd { kLand, kReturn, kHold };

struct ControllerParams {
  FollowerParams follower;
  SafetyParams safety;
  CommandParams commands;
  double pre_stream_s = 1.0;        ///< [s] stream before asking for offboard
  double engage_timeout_s = 10.0;   ///< [s] offboard and armed within this, or the path fails
  double odometry_timeout_s = 0.3;  ///< [s] no valid odometry this long: hold
  double status_timeout_s = 2.0;    ///< [s] no VehicleStatus this long: PX4 is gone
  MissionEnd on_mission_end = MissionEnd::kLand;
  void validate() const;
};

enum class Phase { kWaiting, kIdle, kEngaging, kFlying, kSuspended, kHandedOver };
const char* phaseName(Phase phase);

/// swap's view of the vehicle's path, for VehicleState.
enum class PathReport { kIdle, kActive, kArrived, kRejected, kHolding, kSuspended };

struct Report {
  PathReport status = PathReport::kIdle;
  uint64_t path_id = 0;
  uint32_t waypoint = 0;
  double progress = 0;
  double camera_pitch = 0;  ///< [rad] commanded
  bool landed = true;
  std::string note;
};

/// What to send this tick.
struct Output {
  bool offboard_mode = false;       ///< OffboardControlMode (position)
  std::optional<Setpoint> setpoint; ///< swap's world; a TrajectorySetpoint
  std::optional<::px4::common::VehicleCommand_> command;
  std::optional<double> gimbal_pitch;  ///< [rad] a new camera pitch for the gimbal manager
};

/// A path command, already in swap's terms.
struct PathRequest {
  uint64_t path_id = 0;
  bool hold = false;
  std::vector<FollowerWaypoint> waypoints;
  double max_speed = 0;
};

class OffboardController {
 public:
  OffboardController(ControllerParams params, Addressing addressing);

  void onStatus(const Status& status, double now_s);
  /// A usable odometry sample in swap's world (position, yaw, velocity).
  void onOdometry(const core::Vec3& position, double yaw, const core::Vec3& velocity, double now_s);
  /// An odometry sample that cannot be used, and why.
  void onBadOdometry(const std::string& why, double now_s);
  void onAck(const ::px4::common::VehicleCommandAck_& ack, double now_s);
  void onPath(const PathRequest& path, double now_s);
  /// An operator's start or resume: control may be taken back.
  void onOperatorResume(double now_s);
  /// The mission ended: done (land or return, as configured) or aborted (hold).
  void onMissionEnd(bool done, double now_s);

  Output tick(double now_s);

  Phase phase() const { return phase_; }
  const Report& report() const { return report_; }
  uint32_t geofenceViolations() const { return violations_; }
  /// The odometry is fresh and valid.
  bool odometryValid(double now_s) const;

 private:
  void enterPhase(Phase phase, const std::string& note);
  void engage(const PathRequest& path, double now_s);
  void fail(const std::string& why);
  void suspend(const std::string& why);
  void handOver(MissionEnd how, double now_s);
  void tickEngaging(double now_s, Output& out);
  void tickFlying(double now_s, Output& out);
  void follow(const PathRequest& path);
  /// The follower's setpoint after the safety limits (a hold on a violation).
  Setpoint limited(const Setpoint& sp, double dt_s);
  std::string leftOffboardReason() const;

  ControllerParams params_;
  SetpointFollower follower_;
  SafetyLimits safety_;
  CommandSender sender_;
  Phase phase_ = Phase::kWaiting;
  Report report_;
  std::optional<Status> status_;
  double status_s_ = -1;
  // Odometry
  core::Vec3 position_ = core::Vec3::Zero(), velocity_ = core::Vec3::Zero();
  double yaw_ = 0, odometry_s_ = -1;
  std::string odometry_problem_;
  bool holding_for_odometry_ = false;
  // Engaging
  std::optional<PathRequest> pending_;
  double engage_start_s_ = 0;
  bool mode_asked_ = false, arm_asked_ = false;
  bool climb_first_ = false;  // the path starts on the ground: climb to its first waypoint's height first
  uint32_t waypoint_offset_ = 1;  // the follower's points before the command's first waypoint
  // Flying
  double last_tick_s_ = -1;
  bool authorized_ = false;
  bool handing_over_ = false;
  std::optional<double> gimbal_sent_;
  uint32_t violations_ = 0;
  bool rejected_by_limits_ = false;  // the current path broke a safety limit: held, reported rejected
};

}  // namespace swap::px4
