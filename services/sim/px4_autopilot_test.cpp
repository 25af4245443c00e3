#include "sim/px4_autopilot.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "px4/frames.hpp"

namespace swap::sim {
namespace {

using core::Vec3;
using namespace ::px4::common;

constexpr double kDt = 0.02;
const Vec3 kHome(1, 2, 0.14);

double flatGround(const Vec3&) { return kHome.z(); }

VehicleCommand_ command(uint32_t id, float p1 = 0, float p2 = 0, float p3 = 0) {
  VehicleCommand_ c;
  c.command(id);
  c.param1(p1);
  c.param2(p2);
  c.param3(p3);
  c.target_system(1);
  c.target_component(1);
  c.source_system(1);
  c.source_component(191);
  c.from_external(true);
  return c;
}

OffboardControlMode_ positionMode() {
  OffboardControlMode_ m;
  m.position(true);
  return m;
}

TrajectorySetpoint_ setpointNed(const Vec3& p_ned, float yaw = NAN) {
  TrajectorySetpoint_ s;
  s.position({float(p_ned.x()), float(p_ned.y()), float(p_ned.z())});
  s.velocity({NAN, NAN, NAN});
  s.acceleration({NAN, NAN, NAN});
  s.jerk({NAN, NAN, NAN});
  s.yaw(yaw);
  s.yawspeed(NAN);
  return s;
}

struct Flight {
  explicit Flight(AutopilotParams p = {}) : ap(p, kHome, 0.0, flatGround) {}
  Autopilot ap;
  double t = 0;
  /// Runs `seconds`, streaming OffboardControlMode (and `sp`, if any) every 0.05 s while `stream`.
  void run(double seconds, bool stream, const TrajectorySetpoint_* sp = nullptr) {
    for (double end = t + seconds; t < end - 1e-9;) {
      if (stream && std::fmod(t + 1e-9, 0.05) < kDt) {
        ap.offboardMode(positionMode(), t);
        if (sp) ap.setpoint(*sp, t);
      }
      t += kDt;
      ap.step(kDt, t);
    }
  }
  uint8_t send(const VehicleCommand_& c) {
    const auto ack = ap.command(c, t);
    EXPECT_TRUE(ack.has_value());
    return ack ? ack->result() : 255;
  }
  /// Streams, switches to offboard, arms and climbs to `up` m above home.
  void takeOff(double up) {
    hover = setpointNed(px4::enuToNed(kHome + Vec3(0, 0, up)));
    run(1.0, true, &hover);
    ASSERT_EQ(send(command(px4::kCmdSetMode, 1, px4::kMainOffboard)), px4::kAccepted);
    ASSERT_EQ(send(command(px4::kCmdArmDisarm, 1)), px4::kAccepted);
    run(8.0, true, &hover);
  }
  /// Runs until `after` simulated seconds past the takeoff (the faults' times count from it).
  void runToAfterTakeoff(double after, bool stream, const TrajectorySetpoint_* sp = nullptr) {
    double took_off = -1;
    for (const auto& e : ap.events())
      if (e.what == "took off" && took_off < 0) took_off = e.t;
    ASSERT_GE(took_off, 0) << "not taken off";
    run(took_off + after - t, stream, sp);
  }
  TrajectorySetpoint_ hover;
};

TEST(Px4Autopilot, StartsLandedAndDisarmed) {
  Flight f;
  EXPECT_TRUE(f.ap.landed());
  EXPECT_FALSE(f.ap.armed());
  EXPECT_EQ(f.ap.position(), kHome);
}

TEST(Px4Autopilot, OffboardNeedsTheStreamFirst) {
  Flight f;
  EXPECT_EQ(f.send(command(px4::kCmdSetMode, 1, px4::kMainOffboard)), px4::kTemporarilyRejected);
  f.run(0.5, true);
  EXPECT_EQ(f.send(command(px4::kCmdSetMode, 1, px4::kMainOffboard)), px4::kAccepted);
  EXPECT_EQ(f.ap.navState(), px4::kNavOffboard);
}

TEST(Px4Autopilot, ClimbsToThePositionSetpointWithLag) {
  Flight f;
  f.hover = setpointNed(px4::enuToNed(kHome + Vec3(0, 0, 2.0)));
  f.run(1.0, true, &f.hover);
  ASSERT_EQ(f.send(command(px4::kCmdSetMode, 1, px4::kMainOffboard)), px4::kAccepted);
  ASSERT_EQ(f.send(command(px4::kCmdArmDisarm, 1)), px4::kAccepted);
  f.run(0.5, true, &f.hover);
  EXPECT_FALSE(f.ap.landed());
  EXPECT_LT(f.ap.position().z(), kHome.z() + 1.5);  // a real controller lags its setpoint
  f.run(8.0, true, &f.hover);
  EXPECT_NEAR((f.ap.position() - (kHome + Vec3(0, 0, 2.0))).norm(), 0.0, 0.05);
}

TEST(Px4Autopilot, LosingTheStreamTakesTheConfiguredActionAfterComOfLossT) {
  AutopilotParams p;
  p.offboard_loss_action = px4::LossAction::kHold;
  Flight f(p);
  f.takeOff(2.0);
  ASSERT_EQ(f.ap.navState(), px4::kNavOffboard);
  f.run(0.9, false);  // silent, but within COM_OF_LOSS_T (1 s) of the last message
  EXPECT_EQ(f.ap.navState(), px4::kNavOffboard);
  f.run(0.2, false);
  EXPECT_EQ(f.ap.navState(), px4::kNavLoiter);
  ASSERT_EQ(f.ap.failsafeDelays().size(), 1u);
  EXPECT_NEAR(f.ap.failsafeDelays()[0], 1.0, 0.05);
  EXPECT_NEAR(f.ap.position().z(), kHome.z() + 2.0, 0.1);  // holds where it was
  // A companion that goes on sending setpoints now is sending them outside offboard.
  f.run(0.5, true, &f.hover);
  EXPECT_GT(f.ap.setpointsWhileReleased(), 0u);
  EXPECT_NEAR(f.ap.lastReleasedSetpointS(), 0.55, 0.05);  // the stream's last, 0.5 s on
  EXPECT_EQ(f.ap.navState(), px4::kNavLoiter);  // the stream alone does not bring offboard back
}

TEST(Px4Autopilot, ArmingDeniedByFailingChecks) {
  AutopilotParams p;
  p.faults.deny_arming = true;
  Flight f(p);
  f.run(0.5, true);
  EXPECT_EQ(f.send(command(px4::kCmdArmDisarm, 1)), px4::kDenied);
  EXPECT_FALSE(f.ap.armed());
  EXPECT_FALSE(f.ap.status(f.t).preflight_checks_pass);
}

TEST(Px4Autopilot, CommandsForAnotherSystemAreDroppedUnanswered) {
  Flight f;
  auto c = command(px4::kCmdArmDisarm, 1);
  c.target_system(7);
  EXPECT_FALSE(f.ap.command(c, 0).has_value());
  c.target_system(0);  // broadcast
  EXPECT_TRUE(f.ap.command(c, 0).has_value());
}

TEST(Px4Autopilot, AckEchoesTheSenderAndUnknownCommandsAreUnsupported) {
  Flight f;
  auto c = command(31000);
  c.source_system(9);
  c.source_component(42);
  const auto ack = f.ap.command(c, 0);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->result(), px4::kUnsupported);
  EXPECT_EQ(ack->target_system(), 9);
  EXPECT_EQ(ack->target_component(), 42);
}

TEST(Px4Autopilot, LandsAndDisarms) {
  Flight f;
  f.takeOff(2.0);
  ASSERT_EQ(f.send(command(px4::kCmdSetMode, 1, px4::kMainAuto, px4::kAutoLand)), px4::kAccepted);
  f.run(4.0, false);  // 2 m at 0.7 m/s
  EXPECT_TRUE(f.ap.landed());
  f.run(2.5, false);  // COM_DISARM_LAND
  EXPECT_FALSE(f.ap.armed());
}

TEST(Px4Autopilot, EkfResetShiftsTheLocalFrameNotTheVehicle) {
  AutopilotParams p;
  p.faults.ekf_reset_at_s = 9.0;  // after the takeoff
  p.faults.ekf_reset_shift = {3, -2, 0.5};
  p.faults.ekf_reset_yaw_deg = 30;
  Flight f(p);
  f.takeOff(2.0);
  f.runToAfterTakeoff(8.5, true, &f.hover);
  const Vec3 before = f.ap.position();
  const auto o1 = f.ap.odometry(f.t);
  f.runToAfterTakeoff(9.5, true, &f.hover);  // the old setpoint is now elsewhere in the world
  const auto o2 = f.ap.odometry(f.t);
  ASSERT_TRUE(o1 && o2);
  EXPECT_EQ(o2->reset_counter(), o1->reset_counter() + 1);
  // Odometry in the new local frame: where the vehicle is, seen from the shifted origin.
  const Vec3 local = px4::nedToEnu(Vec3(o2->position()[0], o2->position()[1], o2->position()[2]));
  const Vec3 world = Eigen::AngleAxisd(core::degToRad(30), Vec3::UnitZ()) * local + Vec3(3, -2, 0.5);
  EXPECT_NEAR((world - f.ap.position()).norm(), 0.0, 1e-3);
  // Holding the old local coordinates flies it away from where it was: what a bridge must prevent.
  f.run(6.0, true, &f.hover);
  EXPECT_GT((f.ap.position() - before).norm(), 2.0);
}

TEST(Px4Autopilot, OdometryFaults) {
  AutopilotParams p;
  p.faults.odometry_nan_at_s = 10.0;  // after the takeoff
  p.faults.odometry_stop_at_s = 13.0;
  p.faults.odometry_fault_s = 1.0;
  Flight f(p);
  f.takeOff(2.0);
  f.runToAfterTakeoff(9.5, true, &f.hover);
  ASSERT_TRUE(f.ap.odometry(f.t));
  EXPECT_FALSE(std::isnan(f.ap.odometry(f.t)->q()[0]));
  f.runToAfterTakeoff(10.5, true, &f.hover);
  auto o = f.ap.odometry(f.t);
  ASSERT_TRUE(o);
  EXPECT_TRUE(std::isnan(o->q()[0]));
  f.runToAfterTakeoff(11.5, true, &f.hover);
  ASSERT_TRUE(f.ap.odometry(f.t));
  EXPECT_FALSE(std::isnan(f.ap.odometry(f.t)->q()[0]));
  f.runToAfterTakeoff(13.5, true, &f.hover);
  EXPECT_FALSE(f.ap.odometry(f.t).has_value());
  f.runToAfterTakeoff(14.5, true, &f.hover);
  EXPECT_TRUE(f.ap.odometry(f.t).has_value());
}

TEST(Px4Autopilot, TakeoverLeavesOffboardForPositionMode) {
  AutopilotParams p;
  p.faults.takeover_at_s = 10.0;  // after the takeoff
  Flight f(p);
  f.takeOff(2.0);
  f.runToAfterTakeoff(9.5, true, &f.hover);
  EXPECT_EQ(f.ap.navState(), px4::kNavOffboard);
  f.runToAfterTakeoff(10.5, true, &f.hover);
  EXPECT_EQ(f.ap.navState(), px4::kNavPosition);
  EXPECT_EQ(f.ap.status(f.t).user_intention, px4::kNavPosition);
  EXPECT_EQ(f.ap.failsafes(), 0u);  // not a failsafe: the pilot asked
}

TEST(Px4Autopilot, AnswersFormatRequestsWithItsReleasesHashes) {
  for (auto release : {px4::Release::kV1_15, px4::Release::kV1_16}) {
    AutopilotParams p;
    p.release = release;
    Flight f(p);
    MessageFormatRequest_ r;
    r.protocol_version(1);
    std::array<char, 50> name{};
    std::strcpy(name.data(), "fmu/out/vehicle_status");
    r.topic_name(name);
    const auto out = f.ap.formatResponse(r, 0);
    EXPECT_TRUE(out.success());
    EXPECT_EQ(out.message_hash(), px4::Interface::of(release).status.format_hash);
    std::strcpy(name.data(), "fmu/out/no_such_topic");
    r.topic_name(name);
    EXPECT_FALSE(f.ap.formatResponse(r, 0).success());
  }
}

}  // namespace
}  // namespace swap::sim
