#include "sim/vehicle.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swap::sim {
namespace {

// Steps until arrival (or a time limit), recording the largest speed and yaw rate seen.
struct Flight {
  double max_speed = 0.0;
  double max_yaw_rate = 0.0;
  double max_accel = 0.0;
  double time = 0.0;
};

Flight fly(VehicleModel& v, double dt = 0.01, double limit_s = 200.0) {
  Flight f;
  double prev_speed = v.state().velocity.norm();
  while (!v.state().arrived && f.time < limit_s) {
    v.step(dt);
    f.time += dt;
    const double speed = v.state().velocity.norm();
    f.max_speed = std::max(f.max_speed, speed);
    f.max_yaw_rate = std::max(f.max_yaw_rate, std::abs(v.state().yaw_rate));
    // The last step lands exactly on the goal and may be shorter than the braking profile.
    if (!v.state().arrived) f.max_accel = std::max(f.max_accel, std::abs(speed - prev_speed) / dt);
    prev_speed = speed;
  }
  return f;
}

TEST(Vehicle, ArrivesAtAWaypointWithinTheVelocityLimit) {
  VehicleParams p;
  p.max_speed_mps = 1.5;
  p.max_acceleration_mps2 = 1.0;
  VehicleModel v(p, {0, 0, 1, 0});
  v.setPath({{10, 0, 1, 0}}, 7);
  EXPECT_EQ(v.state().path_id, 7u);
  EXPECT_FALSE(v.state().arrived);
  const Flight f = fly(v);
  ASSERT_TRUE(v.state().arrived);
  EXPECT_NEAR(v.state().pose.x, 10.0, 1e-9);
  EXPECT_NEAR(v.state().distance_flown_m, 10.0, 1e-6);
  EXPECT_DOUBLE_EQ(v.state().progress, 1.0);
  EXPECT_LE(f.max_speed, 1.5 + 1e-9);
  EXPECT_GT(f.max_speed, 1.45);
  EXPECT_LE(f.max_accel, 1.0 + 1e-6);
  // Trapezoid: 10 m at 1.5 m/s with 1.5 s ramps each way: 10/1.5 + 1.5 = 8.17 s.
  EXPECT_NEAR(f.time, 10.0 / 1.5 + 1.5, 0.1);
}

TEST(Vehicle, SlowsDownForASharpCorner) {
  VehicleParams p;
  VehicleModel v(p, {0, 0, 1, 0});
  v.setPath({{5, 0, 1, 0}, {5, 5, 1, 0}});
  double speed_at_corner = 1e9;
  while (!v.state().arrived) {
    v.step(0.01);
    if (std::abs(v.state().pose.x - 5.0) < 1e-9 && std::abs(v.state().pose.y) < 0.02)
      speed_at_corner = std::min(speed_at_corner, v.state().velocity.norm());
  }
  EXPECT_LT(speed_at_corner, 0.2);  // a 90 deg turn is taken (nearly) from standstill
  EXPECT_NEAR(v.state().distance_flown_m, 10.0, 1e-3);  // a step across the corner cuts it slightly
}

TEST(Vehicle, YawRateIsLimitedAndFinalYawReached) {
  VehicleParams p;
  p.max_yaw_rate_dps = 30.0;
  VehicleModel v(p, {0, 0, 1, 0});
  v.setPath({{1, 0, 1, M_PI / 2}});
  const Flight f = fly(v);
  ASSERT_TRUE(v.state().arrived);
  EXPECT_NEAR(v.state().pose.yaw, M_PI / 2, 2.0 * M_PI / 180.0);
  EXPECT_LE(f.max_yaw_rate, 30.0 * M_PI / 180.0 + 1e-9);
  EXPECT_GE(f.time, 3.0 - 0.05);  // 90 deg at 30 deg/s
  // Turning in place: a waypoint at the current position with a new yaw.
  v.setPath({{1, 0, 1, -M_PI / 2}});
  fly(v);
  EXPECT_TRUE(v.state().arrived);
  EXPECT_NEAR(v.state().pose.yaw, -M_PI / 2, 2.0 * M_PI / 180.0);
  EXPECT_NEAR(v.state().pose.x, 1.0, 1e-12);
}

TEST(Vehicle, GimbalSlewsToTheWaypointPitchWithinItsRange) {
  VehicleParams p;
  p.gimbal_min_pitch_deg = -90;
  p.gimbal_max_pitch_deg = 30;
  p.gimbal_rate_dps = 90;
  VehicleModel v(p, {0, 0, 1, 0});
  v.setPath({{0.5, 0, 1, 0}, {1, 0, 1, 0}}, 1, {-0.5, -M_PI / 2});
  double max_rate = 0, previous = 0;
  while (!v.state().arrived) {
    v.step(0.01);
    max_rate = std::max(max_rate, std::abs(v.state().camera_pitch - previous) / 0.01);
    previous = v.state().camera_pitch;
  }
  EXPECT_NEAR(v.state().camera_pitch, -M_PI / 2, 2.0 * M_PI / 180.0);
  EXPECT_LE(max_rate, M_PI / 2 + 1e-9);
  // Beyond the range: clamped to +30 deg. A level path brings it back to 0.
  v.setPath({{1, 0, 1, 0}}, 2, {1.2});
  while (!v.state().arrived) v.step(0.01);
  EXPECT_NEAR(v.state().camera_pitch, M_PI / 6, 2.0 * M_PI / 180.0);
  v.setPath({{2, 0, 1, 0}}, 3);
  while (!v.state().arrived) v.step(0.01);
  EXPECT_NEAR(v.state().camera_pitch, 0.0, 2.0 * M_PI / 180.0);
  EXPECT_THROW(v.setPath({{2, 0, 1, 0}}, 4, {0.1, 0.2}), std::invalid_argument);
  EXPECT_THROW(v.setPath({{2, 0, 1, 0}}, 4, {NAN}), std::invalid_argument);
  VehicleParams bad = p;
  bad.gimbal_min_pitch_deg = 10;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Vehicle, CollisionsAreCountedAsEvents) {
  const World w = test::worldFromYaml(R"(
bounds: {min: [-5, -5, 0], max: [15, 5, 5]}
start: {x: 0, y: 0, z: 1}
objects:
  - {name: wall_a, transform: {translation: [3, 0, 1.5]}, box: {size: [0.5, 6, 3]}}
  - {name: wall_b, transform: {translation: [7, 0, 1.5]}, box: {size: [0.02, 6, 3]}}
)");
  const RayCaster caster(w.soup);
  const CollisionChecker checker(caster, {0.38, 0.38, 0.24});
  VehicleParams p;
  p.max_speed_mps = 2.0;
  VehicleModel v(p, {0, 0, 1, 0}, &checker);
  v.setPath({{10, 0, 1, 0}});
  fly(v, 0.1);  // 0.2 m per step at full speed: the 2 cm wall is still caught by sub-steps
  EXPECT_TRUE(v.state().arrived);
  EXPECT_EQ(v.state().collisions, 2u);  // many steps inside wall_a, but one event per wall
  EXPECT_FALSE(v.state().in_collision);
}

TEST(Vehicle, NewPathHoldAndTeleport) {
  VehicleModel v(VehicleParams{}, {0, 0, 1, 0});
  v.setPath({{10, 0, 1, 0}});
  for (int i = 0; i < 300; ++i) v.step(0.01);
  const double x = v.state().pose.x;
  EXPECT_GT(x, 1.0);
  v.setPath({{x, 5, 1, 0}}, 2);  // sideways: starts from standstill where it is
  v.step(0.01);
  EXPECT_LE(v.state().velocity.norm(), 0.011);
  EXPECT_NEAR(v.state().pose.x, x, 1e-9);
  v.hold();
  v.step(0.01);
  EXPECT_TRUE(v.state().arrived);
  EXPECT_DOUBLE_EQ(v.state().velocity.norm(), 0.0);
  const double d = v.state().distance_flown_m;
  v.teleport({x, 3, 1, 0}, v.state().time_s + 1.0);
  EXPECT_NEAR(v.state().distance_flown_m - d, 3.0, 0.01);
  EXPECT_THROW(v.setPath({{NAN, 0, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(v.step(0.0), std::invalid_argument);
  VehicleParams bad;
  bad.max_speed_mps = -1;
  EXPECT_THROW(VehicleModel(bad, {0, 0, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace swap::sim
