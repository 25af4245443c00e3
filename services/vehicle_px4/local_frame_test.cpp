#include "vehicle_px4/local_frame.hpp"

#include <gtest/gtest.h>

#include "px4/frames.hpp"
#include "px4/px4_types.hpp"

namespace swap::px4 {
namespace {

using core::Vec3;

::px4::common::VehicleOdometry_ odometry(const Vec3& p_ned, double yaw_ned, const Vec3& v_ned, uint8_t resets) {
  ::px4::common::VehicleOdometry_ o;
  o.pose_frame(kFrameNed);
  o.velocity_frame(kFrameNed);
  o.position({float(p_ned.x()), float(p_ned.y()), float(p_ned.z())});
  const core::Quat q(Eigen::AngleAxisd(yaw_ned, Vec3::UnitZ()));
  o.q({float(q.w()), float(q.x()), float(q.y()), float(q.z())});
  o.velocity({float(v_ned.x()), float(v_ned.y()), float(v_ned.z())});
  o.reset_counter(resets);
  return o;
}

TEST(LocalFrame, PoseInSwapsWorld) {
  LocalFrame f;
  std::string why;
  // 2 m north, 1 m east, 3 m up, heading east (PX4 yaw pi/2), flying north at 1 m/s.
  const auto w = f.toWorld(odometry({2, 1, -3}, M_PI / 2, {1, 0, 0}, 0), 0, why);
  ASSERT_TRUE(w) << why;
  EXPECT_TRUE(w->position.isApprox(Vec3(1, 2, 3), 1e-6));
  EXPECT_NEAR(w->yaw, 0.0, 1e-6);  // east is swap's yaw 0
  EXPECT_TRUE(w->velocity.isApprox(Vec3(0, 1, 0), 1e-6));
  EXPECT_TRUE((w->orientation * Vec3::UnitX()).isApprox(Vec3::UnitX(), 1e-6));
}

TEST(LocalFrame, InvalidOdometryIsNamed) {
  LocalFrame f;
  std::string why;
  auto o = odometry({0, 0, -1}, 0, {0, 0, 0}, 0);
  o.q({NAN, 0, 0, 0});
  EXPECT_FALSE(f.toWorld(o, 0, why));
  EXPECT_NE(why.find("invalid"), std::string::npos);
  o = odometry({0, 0, -1}, 0, {0, 0, 0}, 0);
  o.pose_frame(kFrameUnknown);
  EXPECT_FALSE(f.toWorld(o, 0, why));
  EXPECT_NE(why.find("frame"), std::string::npos);
}

TEST(LocalFrame, AnEkfResetDoesNotMoveTheVehicleInSwapsWorld) {
  LocalFrame f;
  std::string why;
  const auto before = f.toWorld(odometry({2, 1, -3}, 0.3, {0, 0, 0}, 4), 0.0, why);
  ASSERT_TRUE(before);
  // PX4 resets: the same vehicle now reads 5 m further north, 1 m east and 40 deg turned.
  const auto after = f.toWorld(odometry({7, 2, -3}, 0.3 + core::degToRad(40), {0, 0, 0}, 5), 0.02, why);
  ASSERT_TRUE(after);
  EXPECT_TRUE(after->position.isApprox(before->position, 1e-5));
  EXPECT_NEAR(core::wrapAngle(after->yaw - before->yaw), 0.0, 1e-5);
  EXPECT_EQ(f.resets(), 1u);
  // A setpoint at the vehicle's world position goes out in the new local coordinates.
  EXPECT_TRUE(f.positionToNed(before->position).isApprox(Vec3(7, 2, -3), 1e-4));
  EXPECT_NEAR(core::wrapAngle(f.yawToNed(before->yaw) - (0.3 + core::degToRad(40))), 0.0, 1e-5);
  // And motion after the reset is motion in the world.
  const auto moved = f.toWorld(odometry({8, 2, -3}, 0.3 + core::degToRad(40), {0, 0, 0}, 5), 0.04, why);
  ASSERT_TRUE(moved);
  EXPECT_NEAR((moved->position - before->position).norm(), 1.0, 1e-5);
}

}  // namespace
}  // namespace swap::px4
