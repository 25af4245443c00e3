#include "vehicle_px4/safety_limits.hpp"

#include <cstdio>

#include "core/params.hpp"

namespace swap::px4 {
namespace {

std::string text(const core::Vec3& p) {
  char s[64];
  std::snprintf(s, sizeof(s), "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return s;
}

}  // namespace

void SafetyParams::validate() const {
  core::ParamCheck()
      .rule("geofence.bounds", bounds.valid(), "max must exceed min on every axis")
      .range("geofence.margin_m", margin_m, {0, 100})
      .range("max_speed_mps", max_speed_mps, {0.1, 20})
      .done();
}

SafetyLimits::SafetyLimits(SafetyParams params) : params_(params) {
  params_.validate();
  const core::Vec3 m = core::Vec3::Constant(params_.margin_m);
  fence_ = {params_.bounds.min - m, params_.bounds.max + m};
}

core::Vec3 SafetyLimits::clamp(const core::Vec3& p) const { return p.cwiseMax(fence_.min).cwiseMin(fence_.max); }

std::string SafetyLimits::check(const core::Vec3& position, const core::Vec3& velocity, double dt_s) const {
  if (!position.allFinite() || !velocity.allFinite()) return "a setpoint is not finite";
  if (!fence_.contains(position)) return "setpoint " + text(position) + " outside the geofence";
  const double limit = params_.max_speed_mps;
  if (velocity.norm() > limit * 1.001)
    return "setpoint velocity " + std::to_string(velocity.norm()).substr(0, 4) + " m/s above the limit";
  // The step from the last setpoint, with a little slack for the stream's jitter.
  if (has_last_ && dt_s > 0 && (position - last_).norm() > limit * dt_s * 1.5 + 0.05)
    return "setpoint " + text(position) + " jumps " + std::to_string((position - last_).norm()).substr(0, 4) +
           " m from the last one: faster than the speed limit";
  return "";
}

std::string SafetyLimits::checkVehicle(const core::Vec3& position) const {
  return fence_.contains(position) ? "" : "the vehicle at " + text(position) + " is outside the geofence";
}

}  // namespace swap::px4
