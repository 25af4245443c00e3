#include "px4/frames.hpp"

#include <gtest/gtest.h>

namespace swap::px4 {
namespace {

using core::Quat;
using core::Vec3;

Quat yawPitchRoll(double yaw, double pitch, double roll) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

void expectSameRotation(const Quat& a, const Quat& b) {
  EXPECT_NEAR(std::abs(a.dot(b)), 1.0, 1e-9) << a.coeffs().transpose() << " vs " << b.coeffs().transpose();
}

TEST(Frames, PositionsAndVelocitiesSwapAxes) {
  // 1 m east, 2 m north, 3 m up is 2 m north, 1 m east, 3 m up (z down -3) in NED.
  EXPECT_EQ(enuToNed(Vec3(1, 2, 3)), Vec3(2, 1, -3));
  EXPECT_EQ(nedToEnu(Vec3(2, 1, -3)), Vec3(1, 2, 3));
  EXPECT_EQ(fluToFrd(Vec3(1, 2, 3)), Vec3(1, -2, -3));
  EXPECT_EQ(frdToFlu(Vec3(1, -2, -3)), Vec3(1, 2, 3));
}

TEST(Frames, LevelVehicleFacingEastIsPx4YawNinetyDegrees) {
  // swap yaw 0 faces east; PX4 measures from north, clockwise: east is +pi/2.
  const Quat q = enuFluToNedFrd(Quat::Identity());
  const Quat expected(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));  // about NED's down axis
  expectSameRotation(q, expected);
  EXPECT_NEAR(enuYawToNed(0.0), M_PI / 2, 1e-12);
}

TEST(Frames, LevelVehicleFacingNorthIsPx4YawZero) {
  const Quat q = enuFluToNedFrd(yawPitchRoll(M_PI / 2, 0, 0));
  expectSameRotation(q, Quat::Identity());
  EXPECT_NEAR(enuYawToNed(M_PI / 2), 0.0, 1e-12);
}

TEST(Frames, BodyAxesMapToTheSameWorldDirections) {
  // Whatever the attitude, a body vector rotated into the world gives the same physical
  // direction in both conventions.
  for (const Quat& q_enu : {yawPitchRoll(0.3, 0.2, -0.1), yawPitchRoll(-2.9, -0.4, 0.5), yawPitchRoll(3.1, 0, 0)}) {
    const Quat q_ned = enuFluToNedFrd(q_enu);
    for (const Vec3& body_flu : {Vec3::UnitX().eval(), Vec3::UnitY().eval(), Vec3(0.3, -0.5, 0.8)}) {
      const Vec3 world_enu = q_enu * body_flu;
      const Vec3 world_ned = q_ned * fluToFrd(body_flu);
      EXPECT_TRUE(enuToNed(world_enu).isApprox(world_ned, 1e-9));
    }
  }
}

TEST(Frames, AttitudeRoundTrips) {
  for (const Quat& q : {yawPitchRoll(0.3, 0.2, -0.1), yawPitchRoll(-2.9, -0.4, 0.5), Quat::Identity()})
    expectSameRotation(nedFrdToEnuFlu(enuFluToNedFrd(q)), q);
}

TEST(Frames, YawWrapsAroundIntoMinusPiPi) {
  // swap yaw -pi/2 (south) is PX4 pi (south), never 3pi/2.
  EXPECT_NEAR(std::abs(enuYawToNed(-M_PI / 2)), M_PI, 1e-12);
  // swap yaw pi (west) is PX4 -pi/2.
  EXPECT_NEAR(enuYawToNed(M_PI), -M_PI / 2, 1e-12);
  // swap yaw 3pi/4 (north-west) is PX4 -pi/4.
  EXPECT_NEAR(enuYawToNed(3 * M_PI / 4), -M_PI / 4, 1e-12);
  for (double yaw = -7.0; yaw <= 7.0; yaw += 0.37) {
    const double ned = enuYawToNed(yaw);
    EXPECT_GE(ned, -M_PI);
    EXPECT_LE(ned, M_PI);
    EXPECT_NEAR(core::wrapAngle(nedYawToEnu(ned) - yaw), 0.0, 1e-9);
  }
}

TEST(Frames, YawOfTheAttitudeMatchesTheYawMap) {
  for (double yaw = -3.0; yaw <= 3.0; yaw += 0.5) {
    const Quat q_ned = enuFluToNedFrd(yawPitchRoll(yaw, 0, 0));
    const Vec3 forward = q_ned * Vec3::UnitX();  // NED
    EXPECT_NEAR(core::wrapAngle(std::atan2(forward.y(), forward.x()) - enuYawToNed(yaw)), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace swap::px4
