#pragma once
// PX4's local frame and swap's world. swap's world is PX4's local frame at the bridge's start
// (the EKF's origin, in ENU: x east, y north, z up). When PX4 resets its estimate (a new
// reset_counter in VehicleOdometry: a GNSS or vision fix moves its origin or heading), the
// local frame jumps while the vehicle does not; the frame map absorbs the jump, so that swap's
// pose of the vehicle and its map stay continuous and setpoints keep pointing at the same world
// places.

#include <cstdint>
#include <optional>
#include <string>

#include "core/geometry.hpp"
#include "px4/px4_interface.hpp"

namespace swap::px4 {

/// A vehicle pose in swap's world, from one odometry sample.
struct WorldPose {
  core::Vec3 position;
  core::Quat orientation;  ///< body FLU to world ENU
  core::Vec3 velocity;     ///< world
  double yaw = 0;          ///< ENU heading
};

class LocalFrame {
 public:
  /// The odometry in swap's world, or why it cannot be used (NaN pose, unknown frame): `why`.
  std::optional<WorldPose> toWorld(const ::px4::common::VehicleOdometry_& odometry, double now_s, std::string& why);

  /// A world position, velocity or heading in PX4's current local NED frame.
  core::Vec3 positionToNed(const core::Vec3& world) const;
  core::Vec3 velocityToNed(const core::Vec3& world) const;
  double yawToNed(double world_yaw) const;

  uint32_t resets() const { return resets_; }

 private:
  // world = R(yaw_) * local_enu + offset_
  double yaw_ = 0;
  core::Vec3 offset_ = core::Vec3::Zero();
  std::optional<uint8_t> reset_counter_;
  std::optional<WorldPose> last_;
  double last_s_ = 0;
  uint32_t resets_ = 0;
};

}  // namespace swap::px4
