#include "sim/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry.hpp"

namespace swap::sim {
namespace {

// Flies `metres` along +x from the origin in 0.1 m steps.
void flyStraight(OdometryError& e, double metres) {
  for (int i = 0; i <= int(std::lround(metres * 10)); ++i) e.advance(Eigen::Vector3d(0.1 * i, 0, 2));
}

TEST(OdometryError, NoneIsTheTruth) {
  OdometryError e(OdometryErrorParams{});
  flyStraight(e, 50);
  const Pose4 truth{50, 0, 2, 0.4};
  const Pose4 est = e.estimate(truth, 3);
  EXPECT_DOUBLE_EQ(est.x, 50);
  EXPECT_DOUBLE_EQ(est.yaw, 0.4);
  EXPECT_TRUE(e.drift().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_NEAR(e.distance(), 50, 1e-9);
}

TEST(OdometryError, PositionDriftGrowsWithDistance) {
  OdometryErrorParams p;
  p.drift_percent = 1.0;
  OdometryError e(p);
  flyStraight(e, 100);
  // 1 % of 100 m along a direction that turns every 50 m: at most 1 m, most of it kept.
  EXPECT_LE(e.positionError(), 1.0 + 1e-9);
  EXPECT_GT(e.positionError(), 0.5);
  EXPECT_DOUBLE_EQ(e.yawError(), 0);
  // The estimate of where the robot is, and of a world point, move by the same drift; a command
  // in the estimate's frame flies back to the truth.
  const Pose4 truth{10, 0, 2, 0.0};
  const Pose4 est = e.estimate(truth, 0);
  EXPECT_NEAR((est.position() - truth.position()).norm(), e.positionError(), 1e-9);
  const Pose4 back = e.toTruth(est);
  EXPECT_NEAR((back.position() - truth.position()).norm(), 0, 1e-9);
  // Reproducible from the seed, another seed another drift.
  OdometryError same(p);
  flyStraight(same, 100);
  EXPECT_EQ(same.drift().matrix(), e.drift().matrix());
  p.seed = 2;
  OdometryError other(p);
  flyStraight(other, 100);
  EXPECT_FALSE(other.drift().isApprox(e.drift()));
}

TEST(OdometryError, YawDriftTurnsAndBendsThePosition) {
  OdometryErrorParams p;
  p.yaw_drift_deg_per_100m = 4.0;
  OdometryError e(p);
  flyStraight(e, 100);
  EXPECT_NEAR(std::abs(core::radToDeg(e.yawError())), 4.0, 1e-6);
  // The heading error grew linearly: the position is off by about 100 m * sin(2 deg).
  EXPECT_NEAR(e.positionError(), 100 * std::sin(core::degToRad(2.0)), 0.2);
  const Pose4 est = e.estimate({100, 0, 2, 0.0}, 0);
  EXPECT_NEAR(est.yaw, e.yawError(), 1e-12);
  // A point ahead of the robot turns with the estimate: the map bends.
  const Eigen::Vector3d ahead = e.drift() * Eigen::Vector3d(110, 0, 2);
  EXPECT_NEAR(ahead.y() - est.y, 10 * std::sin(e.yawError()), 1e-6);
}

TEST(OdometryError, WhiteNoiseAndBadParams) {
  OdometryErrorParams p;
  p.position_noise_m = 0.05;
  OdometryError e(p);
  flyStraight(e, 1);
  double sum2 = 0;
  for (uint64_t k = 0; k < 2000; ++k) {
    const Pose4 est = e.estimate({0.1, 0, 2, 0}, k);
    sum2 += (est.x - 0.1) * (est.x - 0.1);
  }
  EXPECT_NEAR(std::sqrt(sum2 / 2000), 0.05, 0.005);
  p.drift_percent = -1;
  EXPECT_THROW(OdometryError{p}, std::invalid_argument);
  p = {};
  p.wander_m = 0;
  EXPECT_THROW(OdometryError{p}, std::invalid_argument);
}

}  // namespace
}  // namespace swap::sim
