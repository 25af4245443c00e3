#include "core/geometry.hpp"

#include <gtest/gtest.h>

using namespace swap::core;

TEST(Geometry, YawRoundTrip) {
  for (double yaw : {-3.0, -1.0, 0.0, 0.5, 3.1}) EXPECT_NEAR(Pose::fromXYZYaw(1, 2, 3, yaw).yaw(), yaw, 1e-12);
}

TEST(Geometry, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(0.25), 0.25, 1e-12);
}

TEST(Geometry, AabbContainsAndVolume) {
  const Aabb box{Vec3(0, 0, 0), Vec3(2, 3, 4)};
  EXPECT_TRUE(box.valid());
  EXPECT_TRUE(box.contains(Vec3(1, 1, 1)));
  EXPECT_FALSE(box.contains(Vec3(-0.1, 1, 1)));
  EXPECT_DOUBLE_EQ(box.volume(), 24.0);
  EXPECT_FALSE((Aabb{Vec3(0, 0, 0), Vec3(0, 1, 1)}).valid());
}
