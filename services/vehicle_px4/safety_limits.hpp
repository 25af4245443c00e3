#pragma once
// The bridge's own safety limits, independent of the planner and of the path follower: every
// setpoint must lie inside the geofence (the exploration bounds grown by a margin) and move no
// faster than the speed limit from the one before; the vehicle itself must stay inside the
// fence. A violation is not sent: the bridge holds the vehicle and reports it.

#include <string>

#include "core/geometry.hpp"

namespace swap::px4 {

struct SafetyParams {
  core::Aabb bounds;          ///< the exploration bounds (swap's world)
  double margin_m = 1.0;      ///< the geofence is the bounds grown by this
  double max_speed_mps = 2.5; ///< no setpoint moves, or asks for, more than this
  void validate() const;
};

class SafetyLimits {
 public:
  explicit SafetyLimits(SafetyParams params);

  /// Why the setpoint must not be sent ("" when it may), `dt_s` after the previous one sent.
  std::string check(const core::Vec3& position, const core::Vec3& velocity, double dt_s) const;
  /// Why the vehicle is where it must not be ("" when it is inside the fence).
  std::string checkVehicle(const core::Vec3& position) const;
  /// The setpoint sent: the next one's motion is measured from it.
  void sent(const core::Vec3& position) { last_ = position, has_last_ = true; }
  /// Forget the previous setpoint (a new stream starts from where the vehicle is).
  void restart() { has_last_ = false; }
  bool inside(const core::Vec3& p) const { return fence_.contains(p); }
  /// The nearest point inside the fence.
  core::Vec3 clamp(const core::Vec3& p) const;
  const core::Aabb& fence() const { return fence_; }

 private:
  SafetyParams params_;
  core::Aabb fence_;
  core::Vec3 last_ = core::Vec3::Zero();
  bool has_last_ = false;
};

}  // namespace swap::px4
