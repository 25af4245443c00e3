#include "px4/px4_types.hpp"

namespace swap::px4 {

std::string navStateName(uint8_t s) {
  switch (s) {
    case kNavManual: return "MANUAL";
    case kNavAltitude: return "ALTCTL";
    case kNavPosition: return "POSCTL";
    case kNavMission: return "AUTO_MISSION";
    case kNavLoiter: return "AUTO_LOITER";
    case kNavReturn: return "AUTO_RTL";
    case kNavAcro: return "ACRO";
    case kNavDescend: return "DESCEND";
    case kNavTermination: return "TERMINATION";
    case kNavOffboard: return "OFFBOARD";
    case kNavStabilized: return "STAB";
    case kNavTakeoff: return "AUTO_TAKEOFF";
    case kNavLand: return "AUTO_LAND";
    default: return "nav_state " + std::to_string(s);
  }
}

std::string commandName(uint32_t c) {
  switch (c) {
    case kCmdReturnToLaunch: return "RETURN_TO_LAUNCH";
    case kCmdLand: return "LAND";
    case kCmdTakeoff: return "TAKEOFF";
    case kCmdSetMode: return "DO_SET_MODE";
    case kCmdArmDisarm: return "ARM_DISARM";
    case kCmdGimbalPitchYaw: return "GIMBAL_MANAGER_PITCHYAW";
    default: return "command " + std::to_string(c);
  }
}

std::string ackResultName(uint8_t r) {
  switch (r) {
    case kAccepted: return "ACCEPTED";
    case kTemporarilyRejected: return "TEMPORARILY_REJECTED";
    case kDenied: return "DENIED";
    case kUnsupported: return "UNSUPPORTED";
    case kFailed: return "FAILED";
    case kInProgress: return "IN_PROGRESS";
    case kCancelled: return "CANCELLED";
    default: return "result " + std::to_string(r);
  }
}

std::string lossActionName(LossAction a) {
  switch (a) {
    case LossAction::kPosition: return "position";
    case LossAction::kAltitude: return "altitude";
    case LossAction::kManual: return "manual";
    case LossAction::kReturn: return "return";
    case LossAction::kLand: return "land";
    case LossAction::kHold: return "hold";
    case LossAction::kTerminate: return "terminate";
    case LossAction::kDisarm: return "disarm";
  }
  return "action " + std::to_string(static_cast<int>(a));
}

}  // namespace swap::px4
