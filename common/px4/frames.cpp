#include "px4/frames.hpp"

namespace swap::px4 {
namespace {

// The rotation taking ENU axes to NED ones (roll pi, then yaw pi/2), and FRD to FLU (roll pi).
const core::Quat& nedFromEnu() {
  static const core::Quat q =
      core::Quat(Eigen::AngleAxisd(M_PI / 2, core::Vec3::UnitZ()) * Eigen::AngleAxisd(M_PI, core::Vec3::UnitX()));
  return q;
}
const core::Quat& fluFromFrd() {
  static const core::Quat q(Eigen::AngleAxisd(M_PI, core::Vec3::UnitX()));
  return q;
}

}  // namespace

core::Quat enuFluToNedFrd(const core::Quat& q_enu_flu) {
  return (nedFromEnu() * q_enu_flu * fluFromFrd()).normalized();
}

core::Quat nedFrdToEnuFlu(const core::Quat& q_ned_frd) {
  return (nedFromEnu().conjugate() * q_ned_frd * fluFromFrd().conjugate()).normalized();
}

double enuYawToNed(double yaw_enu) { return core::wrapAngle(M_PI / 2 - yaw_enu); }
double nedYawToEnu(double yaw_ned) { return core::wrapAngle(M_PI / 2 - yaw_ned); }

}  // namespace swap::px4
