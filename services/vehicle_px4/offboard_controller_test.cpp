// The bridge's decisions against swap_sim's emulated PX4 (the same autopilot the integration
// tests fly), with the messages handed over directly instead of over DDS.
#include "vehicle_px4/offboard_controller.hpp"

#include <gtest/gtest.h>

#include "sim/px4_autopilot.hpp"
#include "vehicle_px4/local_frame.hpp"

namespace swap::px4 {
namespace {

using core::Vec3;

constexpr double kDt = 0.02;  // the autopilot's step; the controller ticks every 0.05 s
const Vec3 kHome(0, 0, 0.14);

ControllerParams controllerParams() {
  ControllerParams p;
  p.safety.bounds = {Vec3(-10, -10, 0), Vec3(10, 10, 6)};
  p.follower.speed_mps = 1.5;
  return p;
}

PathRequest path(uint64_t id, std::vector<Vec3> points, double yaw = 0) {
  PathRequest r;
  r.path_id = id;
  for (const auto& p : points) r.waypoints.push_back({p, yaw, 0.0});
  return r;
}

struct Loop {
  explicit Loop(sim::AutopilotParams ap = {}, ControllerParams cp = controllerParams())
      : autopilot(ap, kHome, 0.0, [](const Vec3&) { return kHome.z(); }), controller(cp, Addressing{}) {}

  sim::Autopilot autopilot;
  OffboardController controller;
  LocalFrame frame;
  double t = 0;
  uint64_t setpoints = 0, modes = 0;

  void run(double seconds) {
    for (double end = t + seconds; t < end - 1e-9;) {
      t += kDt;
      autopilot.step(kDt, t);
      if (auto o = autopilot.odometry(t)) {
        std::string why;
        if (auto w = frame.toWorld(*o, t, why))
          controller.onOdometry(w->position, w->yaw, w->velocity, t);
        else
          controller.onBadOdometry(why, t);
      }
      controller.onStatus(autopilot.status(t), t);
      if (std::fmod(t + 1e-9, 0.05) < kDt) tick();
    }
  }
  void tick() {
    const Output out = controller.tick(t);
    if (out.offboard_mode) {
      ::px4::common::OffboardControlMode_ m;
      m.position(true);
      autopilot.offboardMode(m, t);
      ++modes;
    }
    if (out.setpoint) {
      ::px4::common::TrajectorySetpoint_ s;
      const Vec3 p = frame.positionToNed(out.setpoint->position), v = frame.velocityToNed(out.setpoint->velocity);
      s.position({float(p.x()), float(p.y()), float(p.z())});
      s.velocity({float(v.x()), float(v.y()), float(v.z())});
      s.acceleration({NAN, NAN, NAN});
      s.yaw(float(frame.yawToNed(out.setpoint->yaw)));
      s.yawspeed(NAN);
      autopilot.setpoint(s, t);
      ++setpoints;
    }
    if (out.command)
      if (auto ack = autopilot.command(*out.command, t)) controller.onAck(*ack, t);
  }
  bool runUntil(PathReport status, double timeout) {
    for (double end = t + timeout; t < end;) {
      run(0.1);
      if (controller.report().status == status) return true;
    }
    ADD_FAILURE() << "t=" << t << " phase " << phaseName(controller.phase()) << " status "
                  << static_cast<int>(controller.report().status) << " path " << controller.report().path_id << ": "
                  << controller.report().note;
    return false;
  }
};

TEST(OffboardController, TakesOffAndFliesAPathFromTheGround) {
  Loop l;
  l.run(0.5);
  ASSERT_EQ(l.controller.phase(), Phase::kIdle);
  EXPECT_TRUE(l.controller.report().landed);
  l.controller.onPath(path(1, {{2, 1, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kArrived, 30)) << l.controller.report().note;
  EXPECT_EQ(l.controller.phase(), Phase::kFlying);
  EXPECT_NEAR((l.autopilot.position() - Vec3(2, 1, 1.5)).norm(), 0.0, 0.35);
  EXPECT_EQ(l.autopilot.offboardEntries(), 1u);
  EXPECT_FALSE(l.controller.report().landed);
}

TEST(OffboardController, ArmingDeniedFailsThePathWithPx4sAnswer) {
  sim::AutopilotParams ap;
  ap.faults.deny_arming = true;
  Loop l(ap);
  l.run(0.5);
  l.controller.onPath(path(4, {{0, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kRejected, 10));
  EXPECT_EQ(l.controller.report().path_id, 4u);
  EXPECT_EQ(l.controller.report().note, "PX4 answered DENIED to ARM_DISARM (arm)");
  EXPECT_EQ(l.controller.phase(), Phase::kIdle);
  const auto modes = l.modes;
  l.run(1.0);
  EXPECT_EQ(l.modes, modes);  // the stream stopped
}

// When the emulated PX4 took off (its faults' times count from it).
double takeoffTime(const sim::Autopilot& autopilot) {
  for (const auto& e : autopilot.events())
    if (e.what == "took off") return e.t;
  return -1;
}

TEST(OffboardController, APilotTakeoverSuspendsAndNothingMoreIsSentUntilAResume) {
  sim::AutopilotParams ap;
  ap.faults.takeover_at_s = 4.5;  // after the takeoff; path 1 arrives at about 4 s
  Loop l(ap);
  l.run(0.5);
  l.controller.onPath(path(1, {{0, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kArrived, 11));
  l.controller.onPath(path(2, {{5, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kSuspended, 5));
  ASSERT_GE(takeoffTime(l.autopilot), 0);
  EXPECT_LT(l.t - (takeoffTime(l.autopilot) + 4.5), 1.0);
  EXPECT_NE(l.controller.report().note.find("a pilot took over (PX4 in POSCTL)"), std::string::npos);
  l.controller.onPath(path(3, {{5, 0, 1.5}}), l.t);  // the supervisor's, before it paused: ignored
  l.run(3.0);
  EXPECT_EQ(l.autopilot.setpointsWhileReleased(), 0u);
  EXPECT_EQ(l.controller.phase(), Phase::kSuspended);
  // An operator resumes; the next path takes control back through offboard.
  l.controller.onOperatorResume(l.t);
  l.controller.onPath(path(5, {{5, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kArrived, 20)) << l.controller.report().note;
  EXPECT_EQ(l.autopilot.offboardEntries(), 2u);
}

TEST(OffboardController, InvalidOdometryHoldsThenThePathGoesOn) {
  sim::AutopilotParams ap;
  ap.faults.odometry_nan_at_s = 4.0;  // after the takeoff, once path 1 arrived
  ap.faults.odometry_fault_s = 1.5;
  Loop l(ap);
  l.run(0.5);
  l.controller.onPath(path(1, {{0, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kArrived, 11));
  l.controller.onPath(path(2, {{6, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kHolding, 3));
  EXPECT_NE(l.controller.report().note.find("odometry"), std::string::npos);
  const Vec3 held = l.autopilot.position();
  l.run(1.0);
  EXPECT_LT((l.autopilot.position() - held).norm(), 0.5);
  ASSERT_TRUE(l.runUntil(PathReport::kArrived, 20));
  EXPECT_NEAR((l.autopilot.position() - Vec3(6, 0, 1.5)).norm(), 0.0, 0.35);
}

TEST(OffboardController, AnEkfResetMidPathStillEndsAtTheWorldWaypoint) {
  sim::AutopilotParams ap;
  ap.faults.ekf_reset_at_s = 4.5;  // after the takeoff, once path 1 arrived
  Loop l(ap);
  l.run(0.5);
  l.controller.onPath(path(1, {{0, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kArrived, 11));
  l.controller.onPath(path(2, {{6, 3, 2.0}}), l.t);
  Vec3 last = l.autopilot.position();
  double biggest_step = 0;
  for (int i = 0; i < 300 && !(l.controller.report().status == PathReport::kArrived && l.controller.report().path_id == 2); ++i) {
    l.run(0.1);
    biggest_step = std::max(biggest_step, (l.autopilot.position() - last).norm());
    last = l.autopilot.position();
  }
  EXPECT_EQ(l.controller.report().status, PathReport::kArrived);
  EXPECT_EQ(l.frame.resets(), 1u);
  EXPECT_NEAR((l.autopilot.position() - Vec3(6, 3, 2.0)).norm(), 0.0, 0.35);
  EXPECT_LT(biggest_step, 0.3);  // no lurch towards the old local coordinates
}

TEST(OffboardController, WaypointsOutsideTheGeofenceAreRejected) {
  Loop l;
  l.run(0.5);
  l.controller.onPath(path(9, {{2, 0, 1.5}, {15, 0, 1.5}}), l.t);
  EXPECT_EQ(l.controller.report().status, PathReport::kRejected);
  EXPECT_NE(l.controller.report().note.find("waypoint 1"), std::string::npos);
  EXPECT_EQ(l.controller.phase(), Phase::kIdle);  // nothing was started
}

TEST(OffboardController, MissionDoneLandsAndHandsOver) {
  Loop l;
  l.run(0.5);
  l.controller.onPath(path(1, {{1, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kArrived, 15));
  l.controller.onMissionEnd(true, l.t);
  l.run(1.0);
  EXPECT_EQ(l.controller.phase(), Phase::kHandedOver);
  EXPECT_EQ(l.autopilot.navState(), kNavLand);
  const auto setpoints = l.setpoints;
  l.run(6.0);
  EXPECT_EQ(l.setpoints, setpoints);
  EXPECT_TRUE(l.autopilot.landed());
  EXPECT_FALSE(l.autopilot.armed());
  EXPECT_EQ(l.controller.phase(), Phase::kIdle);
}

TEST(OffboardController, ARestartedBridgeFindingPx4ArmedStartsSuspended) {
  Loop l;
  l.run(0.5);
  l.controller.onPath(path(1, {{0, 0, 1.5}}), l.t);
  ASSERT_TRUE(l.runUntil(PathReport::kArrived, 11));
  // The bridge dies: PX4 keeps its last setpoint until COM_OF_LOSS_T, then holds position.
  OffboardController restarted(controllerParams(), Addressing{});
  std::swap(l.controller, restarted);
  l.frame = LocalFrame{};
  const auto modes = l.modes;
  l.run(3.0);
  EXPECT_EQ(l.controller.phase(), Phase::kSuspended);
  EXPECT_EQ(l.modes, modes);
  EXPECT_EQ(l.autopilot.navState(), kNavPosition);  // COM_OBL_RC_ACT position
  EXPECT_EQ(l.autopilot.failsafes(), 1u);
}

}  // namespace
}  // namespace swap::px4
