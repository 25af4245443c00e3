#include "vehicle_px4/setpoint_follower.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace swap::px4 {
namespace {

using core::Vec3;

/// Flies the follower with a vehicle that tracks the setpoint perfectly; returns the steps taken.
int fly(SetpointFollower& f, Vec3& vehicle, double& yaw, int max_steps, double dt = 0.05,
        std::vector<Setpoint>* trace = nullptr) {
  int n = 0;
  while (!f.arrived() && n < max_steps) {
    const Setpoint sp = f.step(dt, vehicle, yaw);
    if (trace) trace->push_back(sp);
    vehicle = sp.position;
    yaw = sp.yaw;
    ++n;
  }
  return n;
}

TEST(SetpointFollower, FliesThePolylineAtTheSpeedLimitAndArrives) {
  FollowerParams p;
  p.speed_mps = 1.0;
  p.acceleration_mps2 = 1.0;
  SetpointFollower f(p);
  Vec3 v(0, 0, 1);
  double yaw = 0;
  f.follow(7, {{{4, 0, 1}, 0, 0}, {{4, 3, 1}, M_PI / 2, 0.2}}, 0, v, yaw);
  std::vector<Setpoint> trace;
  const int steps = fly(f, v, yaw, 1000, 0.05, &trace);
  EXPECT_TRUE(f.arrived());
  EXPECT_NEAR((v - Vec3(4, 3, 1)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(yaw, M_PI / 2, 0.1);
  // 7 m at 1 m/s plus accelerating, braking and a corner stop: between 7 and 12 s.
  EXPECT_GT(steps * 0.05, 7.0);
  EXPECT_LT(steps * 0.05, 12.0);
  for (std::size_t i = 1; i < trace.size(); ++i) {
    EXPECT_LE((trace[i].position - trace[i - 1].position).norm(), 1.0 * 0.05 + 1e-9);  // never faster
    EXPECT_LE(trace[i].velocity.norm(), 1.0 + 1e-9);
  }
  EXPECT_DOUBLE_EQ(trace.back().camera_pitch, 0.2);
}

TEST(SetpointFollower, APathsMaxSpeedCapsTheCruiseAndTheLimitCapsBoth) {
  FollowerParams p;
  p.speed_mps = 1.5;
  p.max_speed_mps = 2.0;
  SetpointFollower f(p);
  Vec3 v(0, 0, 1);
  double yaw = 0;
  f.follow(1, {{{20, 0, 1}, 0, 0}}, 0.5, v, yaw);
  std::vector<Setpoint> trace;
  fly(f, v, yaw, 2000, 0.05, &trace);
  double fastest = 0;
  for (const auto& s : trace) fastest = std::max(fastest, s.velocity.norm());
  EXPECT_NEAR(fastest, 0.5, 1e-9);
}

TEST(SetpointFollower, TheReferenceWaitsForALaggingVehicle) {
  FollowerParams p;
  p.max_lead_m = 0.5;
  SetpointFollower f(p);
  const Vec3 stuck(0, 0, 1);
  f.follow(1, {{{10, 0, 1}, 0, 0}}, 0, stuck, 0);
  Setpoint sp;
  for (int i = 0; i < 200; ++i) sp = f.step(0.05, stuck, 0);  // the vehicle does not move
  EXPECT_LE((sp.position - stuck).norm(), 0.5 + 0.1);
  EXPECT_FALSE(f.arrived());
}

TEST(SetpointFollower, YawTurnsAtTheRateLimitTheShortWayRound) {
  FollowerParams p;
  p.yaw_rate_dps = 90;
  SetpointFollower f(p);
  const Vec3 at(0, 0, 1);
  // From 170 deg to -170 deg is 20 deg through 180, not 340 back.
  f.follow(1, {{at, core::degToRad(-170), 0}}, 0, at, core::degToRad(170));
  double yaw = core::degToRad(170);
  int steps = 0;
  while (!f.arrived() && steps < 100) {
    yaw = f.step(0.05, at, yaw).yaw;
    ++steps;
  }
  EXPECT_TRUE(f.arrived());
  EXPECT_LE(steps, 8);  // 20 deg at 90 deg/s: about 0.22 s
}

// Inspection viewpoints: short hops with large turns. Each is passed already looking its way.
TEST(SetpointFollower, EachWaypointIsReachedWithItsYaw) {
  FollowerParams p;
  p.speed_mps = 1.5;
  p.yaw_rate_dps = 60;
  SetpointFollower f(p);
  Vec3 v(0, 0, 1);
  double yaw = 0;
  const std::vector<FollowerWaypoint> viewpoints = {
      {{0.5, 0, 1}, M_PI / 2, 0}, {{1.0, 0, 1}, -M_PI / 2, 0}, {{1.5, 0, 1}, 0, 0}, {{3.0, 0, 1}, M_PI, 0}};
  f.follow(3, viewpoints, 0, v, yaw);
  std::size_t next = 0;
  double worst = 0;
  for (int n = 0; n < 4000 && !f.arrived(); ++n) {
    const Setpoint sp = f.step(0.05, v, yaw);
    v = sp.position;
    yaw = sp.yaw;
    if (next < viewpoints.size() && v.x() >= viewpoints[next].position.x() - 1e-6) {  // passing it (along x)
      worst = std::max(worst, std::abs(core::wrapAngle(yaw - viewpoints[next].yaw)));
      ++next;
    }
  }
  EXPECT_TRUE(f.arrived());
  EXPECT_EQ(next, viewpoints.size());
  EXPECT_LT(worst, 5 * M_PI / 180) << "the yaw lagged its viewpoint by " << worst * 180 / M_PI << " deg";
}

// A vehicle that cuts a corner wider than the acceptance radius (PX4's lag, a gust) still
// completes the path: the waypoint counts as passed once the vehicle is beyond it.
TEST(SetpointFollower, AWaypointMissedWideIsPassedNotWaitedForForever) {
  FollowerParams p;
  p.acceptance_radius_m = 0.3;
  SetpointFollower f(p);
  Vec3 v(0, 0, 1);
  double yaw = 0;
  f.follow(5, {{{2, 0, 1}, 0, 0}, {{2, 2, 1}, 0, 0}, {{4, 2, 1}, 0, 0}}, 0, v, yaw);
  int n = 0;
  for (; n < 4000 && !f.arrived(); ++n) {
    const Setpoint sp = f.step(0.05, v, yaw);
    const bool near_corner = (sp.position - Vec3(2, 0, 1)).norm() < 0.8;
    v = sp.position + (near_corner ? Vec3(-0.4, 0.4, 0) : Vec3::Zero());  // inside the corner, 0.57 m off it
    yaw = sp.yaw;
  }
  EXPECT_TRUE(f.arrived()) << "stalled at " << v.transpose();
  EXPECT_NEAR((v - Vec3(4, 2, 1)).norm(), 0.0, 1e-6);
}

TEST(SetpointFollower, HoldAndResumeGoOnWithTheRestOfThePath) {
  SetpointFollower f(FollowerParams{});
  Vec3 v(0, 0, 1);
  double yaw = 0;
  f.follow(3, {{{2, 0, 1}, 0, 0}, {{2, 2, 1}, 0, 0}}, 0, v, yaw);
  for (int i = 0; i < 30; ++i) v = f.step(0.05, v, yaw).position;
  f.hold(v, yaw);
  EXPECT_TRUE(f.holding());
  const Setpoint held = f.step(0.05, v + Vec3(0.1, 0, 0), yaw);
  EXPECT_EQ(held.position, v);
  ASSERT_TRUE(f.resume(v, yaw));
  fly(f, v, yaw, 2000);
  EXPECT_TRUE(f.arrived());
  EXPECT_NEAR((v - Vec3(2, 2, 1)).norm(), 0.0, 1e-6);
}

TEST(SetpointFollower, RefusesNonFiniteWaypoints) {
  SetpointFollower f(FollowerParams{});
  EXPECT_THROW(f.follow(1, {{{NAN, 0, 1}, 0, 0}}, 0, Vec3::Zero(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace swap::px4
