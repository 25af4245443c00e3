#pragma once
// The parts of PX4's vocabulary swap uses (PX4-Autopilot's .msg constants, commander's custom
// modes, MAVLink command ids), and a view of the vehicle's status that does not depend on the
// release's VehicleStatus layout.

#include <cstdint>
#include <string>

namespace swap::px4 {

/// VehicleStatus.nav_state values (the states swap reacts to; others are named by number).
enum NavState : uint8_t {
  kNavManual = 0,
  kNavAltitude = 1,
  kNavPosition = 2,
  kNavMission = 3,
  kNavLoiter = 4,  ///< Hold
  kNavReturn = 5,
  kNavAcro = 10,
  kNavDescend = 12,
  kNavTermination = 13,
  kNavOffboard = 14,
  kNavStabilized = 15,
  kNavTakeoff = 17,
  kNavLand = 18,
};
std::string navStateName(uint8_t nav_state);

/// VehicleStatus.arming_state (PX4 1.15 and later).
enum ArmingState : uint8_t { kDisarmed = 1, kArmed = 2 };

/// VehicleOdometry frames.
enum OdometryFrame : uint8_t { kFrameUnknown = 0, kFrameNed = 1, kFrameFrd = 2, kFrameBodyFrd = 3 };

/// MAVLink commands swap sends on fmu/in/vehicle_command.
enum Command : uint32_t {
  kCmdReturnToLaunch = 20,
  kCmdLand = 21,
  kCmdTakeoff = 22,
  kCmdSetMode = 176,         ///< p1 1 (custom mode), p2 main mode, p3 sub mode
  kCmdArmDisarm = 400,       ///< p1 1 arm, 0 disarm
  kCmdGimbalPitchYaw = 1000, ///< MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW: p1 pitch, p2 yaw [deg], p3/p4 rates, p5 flags
};
std::string commandName(uint32_t command);

/// PX4 custom main modes and the AUTO sub modes for DO_SET_MODE.
enum MainMode : uint8_t { kMainAltitude = 2, kMainPosition = 3, kMainAuto = 4, kMainOffboard = 6 };
enum AutoMode : uint8_t { kAutoLoiter = 3, kAutoReturn = 5, kAutoLand = 6 };

/// VehicleCommandAck.result.
enum AckResult : uint8_t {
  kAccepted = 0,
  kTemporarilyRejected = 1,
  kDenied = 2,
  kUnsupported = 3,
  kFailed = 4,
  kInProgress = 5,
  kCancelled = 6,
};
std::string ackResultName(uint8_t result);

/// What swap needs of VehicleStatus, whatever the release's layout.
struct Status {
  uint64_t timestamp_us = 0;
  uint8_t nav_state = kNavManual;
  uint8_t user_intention = kNavManual;  ///< nav_state_user_intention: the mode the pilot (or swap) asked for
  uint8_t arming_state = kDisarmed;
  bool failsafe = false;
  bool user_took_over = false;          ///< failsafe_and_user_took_over
  bool preflight_checks_pass = false;
  uint8_t system_id = 1, component_id = 1;
  bool armed() const { return arming_state == kArmed; }
};

/// The Status of a release's VehicleStatus message (the fields swap reads are in every layout).
template <class VehicleStatusMessage>
Status statusOf(const VehicleStatusMessage& m) {
  Status s;
  s.timestamp_us = m.timestamp();
  s.nav_state = m.nav_state();
  s.user_intention = m.nav_state_user_intention();
  s.arming_state = m.arming_state();
  s.failsafe = m.failsafe();
  s.user_took_over = m.failsafe_and_user_took_over();
  s.preflight_checks_pass = m.pre_flight_checks_pass();
  s.system_id = m.system_id();
  s.component_id = m.component_id();
  return s;
}

/// A release's VehicleStatus message carrying `s` (the emulated autopilot's).
template <class VehicleStatusMessage>
VehicleStatusMessage statusMessage(const Status& s) {
  VehicleStatusMessage m;
  m.timestamp(s.timestamp_us);
  m.nav_state(s.nav_state);
  m.nav_state_user_intention(s.user_intention);
  m.arming_state(s.arming_state);
  m.failsafe(s.failsafe);
  m.failsafe_and_user_took_over(s.user_took_over);
  m.pre_flight_checks_pass(s.preflight_checks_pass);
  m.system_id(s.system_id);
  m.component_id(s.component_id);
  m.vehicle_type(2);  // rotary wing
  m.system_type(2);   // MAV_TYPE_QUADROTOR
  return m;
}

/// COM_OBL_RC_ACT: what PX4 does when the offboard stream is lost for COM_OF_LOSS_T.
enum class LossAction : uint8_t { kPosition = 0, kAltitude = 1, kManual = 2, kReturn = 3, kLand = 4, kHold = 5, kTerminate = 6, kDisarm = 7 };
std::string lossActionName(LossAction action);

/// The MAVLink ids PX4 answers (it drops commands for other systems and sends no ack).
struct Addressing {
  uint8_t target_system = 1;
  uint8_t target_component = 1;
  uint8_t source_system = 1;
  uint16_t source_component = 191;  ///< MAV_COMP_ID_ONBOARD_COMPUTER; below 1000 (mode executors)
};

}  // namespace swap::px4
