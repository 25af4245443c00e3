#pragma once
// swap's frames and PX4's. swap's world is ENU (x east, y north, z up) and its body FLU (x
// forward, y left, z up); PX4's local world is NED (x north, y east, z down) and its body FRD.
// Both maps are their own inverses: a reflection of the axes, and for orientations the rotation
// the PX4 ROS 2 frame transforms use (q_ned_frd = q_ned_enu * q_enu_flu * q_flu_frd).

#include "core/geometry.hpp"

namespace swap::px4 {

/// ENU <-> NED position or velocity: (y, x, -z).
inline core::Vec3 enuToNed(const core::Vec3& v) { return {v.y(), v.x(), -v.z()}; }
inline core::Vec3 nedToEnu(const core::Vec3& v) { return {v.y(), v.x(), -v.z()}; }

/// FLU <-> FRD body vector: (x, -y, -z).
inline core::Vec3 fluToFrd(const core::Vec3& v) { return {v.x(), -v.y(), -v.z()}; }
inline core::Vec3 frdToFlu(const core::Vec3& v) { return {v.x(), -v.y(), -v.z()}; }

/// Body FLU -> world ENU attitude to body FRD -> world NED attitude, and back.
core::Quat enuFluToNedFrd(const core::Quat& q_enu_flu);
core::Quat nedFrdToEnuFlu(const core::Quat& q_ned_frd);

/// Heading: swap's yaw (0 east, counter-clockwise) to PX4's (0 north, clockwise), in (-pi, pi].
double enuYawToNed(double yaw_enu);
double nedYawToEnu(double yaw_ned);

}  // namespace swap::px4
