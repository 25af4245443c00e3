#pragma once
// An emulated PX4 multirotor autopilot, as swap_vehicle_px4 meets it over the Micro XRCE-DDS
// Agent: the rules of the pinned release's commander (arming checks, modes and their acks, the
// offboard stream requirement with COM_OF_LOSS_T and its COM_OBL_RC_ACT action, auto land and
// disarm), a position controller shaped like mc_pos_control (cascaded P position / P velocity
// loops with feed-forward and PX4's default gains and limits, so the vehicle lags its setpoints as
// a real one does), an EKF whose local frame can be reset, and the gimbal manager's pitch.
// Pure: it never reads a clock and knows no DDS; swap_sim's Px4Link feeds it the messages.
//
// Frames: the emulated EKF's local NED frame is swap's world frame (ENU) turned to NED, until a
// reset shifts it. Not emulated: RC and manual flight (a takeover holds the position), RTL's climb
// to RTL_RETURN_ALT (it returns at its altitude, then lands), the land detector's details,
// battery, wind, estimator drift and noise, VTOL, and every PX4 topic swap does not use.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "px4/px4_interface.hpp"
#include "px4/px4_types.hpp"

namespace swap::sim {

/// Faults a test injects (times in simulated seconds after the first takeoff, < 0: never): a
/// fault meant for the flight must not fall before it when the mission starts late.
struct AutopilotFaults {
  bool deny_arming = false;          ///< preflight checks fail: ARM is DENIED
  double takeover_at_s = -1;         ///< the pilot switches to position mode
  double odometry_nan_at_s = -1;     ///< odometry turns invalid (NaN) for odometry_fault_s
  double odometry_stop_at_s = -1;    ///< odometry stops for odometry_fault_s
  double odometry_fault_s = 2.0;
  double ekf_reset_at_s = -1;        ///< the EKF's local frame jumps by ekf_reset_shift
  core::Vec3 ekf_reset_shift{3.0, -2.0, 0.5};  ///< [m] of the local origin, in the world (ENU)
  double ekf_reset_yaw_deg = 20.0;   ///< and of its heading
};

struct AutopilotParams {
  px4::Release release = px4::Release::kV1_16;
  uint8_t system_id = 1, component_id = 1;           ///< MAV_SYS_ID, MAV_COMP_ID
  double offboard_loss_timeout_s = 1.0;              ///< COM_OF_LOSS_T
  px4::LossAction offboard_loss_action = px4::LossAction::kPosition;  ///< COM_OBL_RC_ACT
  double disarm_landed_s = 2.0;                      ///< COM_DISARM_LAND
  double disarm_preflight_s = 10.0;                  ///< COM_DISARM_PRFLT: armed on the ground, no takeoff
  // mc_pos_control defaults
  double xy_p = 0.95, z_p = 1.0;                     ///< MPC_XY_P, MPC_Z_P [1/s]
  double xy_vel_p = 1.8, z_vel_p = 4.0;              ///< MPC_XY_VEL_P_ACC, MPC_Z_VEL_P_ACC [1/s]
  double max_speed_xy = 12.0;                        ///< MPC_XY_VEL_MAX [m/s]
  double max_speed_up = 3.0, max_speed_down = 1.5;   ///< MPC_Z_VEL_MAX_UP / _DN [m/s]
  double max_acc_xy = 5.0, max_acc_z = 4.0;          ///< MPC_ACC_HOR_MAX, MPC_ACC_UP_MAX [m/s^2]
  double yaw_p = 2.8;                                ///< MC_YAW_P [1/s]
  double max_yaw_rate_dps = 200.0;                   ///< MC_YAWRATE_MAX
  double land_speed = 0.7;                           ///< MPC_LAND_SPEED [m/s]
  double return_speed = 2.0;                         ///< [m/s] horizontal speed of the emulated RTL
  double gimbal_min_pitch_deg = -90, gimbal_max_pitch_deg = 30, gimbal_rate_dps = 120;
  AutopilotFaults faults;
  void validate() const;
};

/// What happened, for the run's report and the fault tests.
struct AutopilotEvent {
  double t = 0;
  std::string what;
};

class Autopilot {
 public:
  /// `ground(p)`: the height of the ground below p (the vehicle lands there).
  using GroundFn = std::function<double(const core::Vec3&)>;
  /// The vehicle stands landed and disarmed at `home` (its box centre) facing `yaw` (ENU).
  Autopilot(AutopilotParams params, const core::Vec3& home, double yaw, GroundFn ground);

  // Messages from the companion computer at simulated time t.
  void offboardMode(const ::px4::common::OffboardControlMode_& m, double t);
  void setpoint(const ::px4::common::TrajectorySetpoint_& m, double t);
  /// The ack; none for a command addressed to another system or component (PX4 drops it).
  std::optional<::px4::common::VehicleCommandAck_> command(const ::px4::common::VehicleCommand_& c, double t);
  ::px4::common::MessageFormatResponse_ formatResponse(const ::px4::common::MessageFormatRequest_& r, double t) const;

  /// Advances by dt to time t (commander, controller, faults).
  void step(double dt, double t);

  /// The EKF's odometry at t; none while the odometry is stopped (a fault).
  std::optional<::px4::common::VehicleOdometry_> odometry(double t) const;
  px4::Status status(double t) const;

  // The truth (the simulator's vehicle).
  const core::Vec3& position() const { return p_; }
  double yaw() const { return yaw_; }
  double cameraPitch() const { return gimbal_; }
  bool landed() const { return landed_; }
  bool armed() const { return armed_; }
  uint8_t navState() const { return nav_; }

  const std::vector<AutopilotEvent>& events() const { return events_; }
  /// Setpoints that arrived while PX4 had left offboard by itself (takeover, failsafe) and no
  /// switch back was asked: a companion must send none then.
  uint64_t setpointsWhileReleased() const { return setpoints_released_; }
  /// How long after PX4 left offboard the last of those arrived [s sim]: setpoints already in
  /// flight when the companion learns of it arrive within its reaction time.
  double lastReleasedSetpointS() const { return last_released_setpoint_s_; }
  uint32_t offboardEntries() const { return offboard_entries_; }
  uint32_t failsafes() const { return failsafes_; }
  /// Per offboard failsafe: how long after the stream's last OffboardControlMode it began.
  const std::vector<double>& failsafeDelays() const { return failsafe_delays_; }

 private:
  using Ack = ::px4::common::VehicleCommandAck_;
  bool offboardSignal(double t) const;
  uint8_t setMode(const ::px4::common::VehicleCommand_& c, double t);
  uint8_t arm(const ::px4::common::VehicleCommand_& c, double t);
  void release(double t);  // PX4 left offboard by itself
  void enter(uint8_t nav_state, double t, const std::string& why);
  void commander(double t);
  void injectFaults(double t);
  void fly(double dt, double t);
  void track(const core::Vec3& p_sp, const core::Vec3& v_ff, const core::Vec3& a_ff, double dt);
  void turn(double yaw_sp, double yawspeed_ff, double dt);
  void note(double t, std::string what);
  // The EKF's local frame (NED, shifted by resets) and the world's.
  core::Vec3 toLocalNed(const core::Vec3& world) const;
  core::Vec3 fromLocalNed(const core::Vec3& local) const;

  AutopilotParams params_;
  px4::Interface interface_;
  GroundFn ground_;
  core::Vec3 home_;
  core::Vec3 p_, v_ = core::Vec3::Zero();
  double yaw_ = 0, gimbal_ = 0, gimbal_target_ = 0;
  bool armed_ = false, landed_ = true;
  uint8_t nav_ = px4::kNavPosition, intention_ = px4::kNavPosition;
  bool failsafe_ = false, released_ = false;
  double landed_since_ = 0, armed_since_ = 0;
  core::Vec3 hold_;  // where a holding mode holds
  double hold_yaw_ = 0;
  // The last offboard inputs.
  double last_ocm_t_ = -1;
  bool ocm_position_ = false, ocm_velocity_ = false;
  ::px4::common::TrajectorySetpoint_ sp_;
  bool has_setpoint_ = false;
  // The EKF's local frame: world = R(shift_yaw) * local_enu + shift.
  core::Vec3 shift_ = core::Vec3::Zero();
  double shift_yaw_ = 0;
  uint8_t reset_counter_ = 0;
  bool odometry_nan_ = false, odometry_stopped_ = false;
  bool took_over_ = false, reset_done_ = false;
  double first_takeoff_ = -1;  // simulated time of the first takeoff; the faults' times count from it
  std::vector<AutopilotEvent> events_;
  uint64_t setpoints_released_ = 0;
  double released_t_ = 0, last_released_setpoint_s_ = 0;
  uint32_t offboard_entries_ = 0, failsafes_ = 0;
  std::vector<double> failsafe_delays_;
};

}  // namespace swap::sim
