#include "vehicle_px4/safety_limits.hpp"

#include <gtest/gtest.h>

namespace swap::px4 {
namespace {

using core::Vec3;

SafetyLimits limits() {
  SafetyParams p;
  p.bounds = {Vec3(-5, -5, 0), Vec3(5, 5, 4)};
  p.margin_m = 1.0;
  p.max_speed_mps = 2.0;
  return SafetyLimits(p);
}

TEST(SafetyLimits, TheFenceIsTheBoundsPlusTheMargin) {
  auto s = limits();
  EXPECT_EQ(s.check(Vec3(5.9, 0, 2), Vec3::Zero(), 0.05), "");
  EXPECT_NE(s.check(Vec3(6.1, 0, 2), Vec3::Zero(), 0.05).find("outside the geofence"), std::string::npos);
  EXPECT_NE(s.check(Vec3(0, 0, -1.5), Vec3::Zero(), 0.05), "");
  EXPECT_NE(s.checkVehicle(Vec3(0, 0, 5.5)), "");
  EXPECT_EQ(s.clamp(Vec3(9, 0, 2)), Vec3(6, 0, 2));
}

TEST(SafetyLimits, SpeedAndJumpsAboveTheLimitAreRefused) {
  auto s = limits();
  EXPECT_NE(s.check(Vec3(0, 0, 2), Vec3(2.5, 0, 0), 0.05).find("above the limit"), std::string::npos);
  s.sent(Vec3(0, 0, 2));
  EXPECT_EQ(s.check(Vec3(0.1, 0, 2), Vec3(2, 0, 0), 0.05), "");
  EXPECT_NE(s.check(Vec3(1.0, 0, 2), Vec3::Zero(), 0.05).find("jumps"), std::string::npos);
  s.restart();  // a new stream: no previous setpoint
  EXPECT_EQ(s.check(Vec3(1.0, 0, 2), Vec3::Zero(), 0.05), "");
}

TEST(SafetyLimits, NonFiniteSetpointsAreRefused) {
  auto s = limits();
  EXPECT_NE(s.check(Vec3(NAN, 0, 2), Vec3::Zero(), 0.05), "");
  EXPECT_NE(s.check(Vec3(0, 0, 2), Vec3(INFINITY, 0, 0), 0.05), "");
}

}  // namespace
}  // namespace swap::px4
