#include "sim/collision.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swap::sim {
namespace {

const Eigen::Vector3d kUnitHalf(1, 1, 1);  // box [-1, 1]^3

bool overlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return triangleBoxOverlap(a, b, c, Eigen::Vector3d::Zero(), kUnitHalf);
}

TEST(TriangleBox, SeparatedByBoxAxis) { EXPECT_FALSE(overlap({2, 0, 0}, {3, 0, 0}, {2, 1, 0})); }

TEST(TriangleBox, CuttingThroughTheBox) { EXPECT_TRUE(overlap({-5, -5, 0}, {5, -5, 0}, {0, 5, 0})); }

TEST(TriangleBox, SmallTriangleInside) { EXPECT_TRUE(overlap({0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0})); }

TEST(TriangleBox, TouchingAFaceCounts) { EXPECT_TRUE(overlap({1, -1, -1}, {1, 1, -1}, {1, 0, 1})); }

TEST(TriangleBox, SeparatedOnlyByTrianglePlane) {
  // AABB overlaps the box, but the plane x + y + z = 3.2 misses the corner (1, 1, 1) (sum 3).
  EXPECT_FALSE(overlap({3.2, 0, 0}, {0, 3.2, 0}, {0, 0, 3.2}));
  EXPECT_TRUE(overlap({2.9, 0, 0}, {0, 2.9, 0}, {0, 0, 2.9}));
}

TEST(TriangleBox, SeparatedOnlyByEdgeCrossAxis) {
  // In the plane z = 0 (which cuts the box) near the vertical edge x = y = 1: the edge x + y = 2.3
  // passes outside the corner, x + y = 1.9 inside.
  EXPECT_FALSE(overlap({1.5, 0.8, 0}, {3, 3, 0}, {0.8, 1.5, 0}));
  EXPECT_TRUE(overlap({1.2, 0.7, 0}, {3, 3, 0}, {0.7, 1.2, 0}));
}

TEST(TriangleBox, RotatedBox) {
  // A wall triangle at x = 1.2: clear of the axis-aligned box, hit by its corner at 45 deg yaw
  // (corner reach sqrt(2) = 1.41).
  const Eigen::Vector3d a(1.2, -5, -5), b(1.2, 5, -5), c(1.2, 0, 5);
  const Eigen::Matrix3d yaw45 = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_FALSE(triangleBoxOverlap(a, b, c, Eigen::Vector3d::Zero(), kUnitHalf));
  EXPECT_TRUE(triangleBoxOverlap(a, b, c, Eigen::Vector3d::Zero(), kUnitHalf, yaw45));
}

TEST(CollisionChecker, RobotBoxAgainstAWall) {
  const World w = test::worldFromYaml(R"(
bounds: {min: [-5, -5, 0], max: [5, 5, 5]}
start: {x: 0, y: 0, z: 1}
objects:
  - name: wall
    transform: {translation: [1.05, 0, 1.5]}
    box: {size: [0.1, 6, 3]}
)");
  const RayCaster caster(w.soup);
  const CollisionChecker checker(caster, {0.38, 0.38, 0.24});
  // Wall face at x = 1.0; half box 0.19.
  EXPECT_FALSE(checker.collides({0.80, 0, 1, 0}));
  EXPECT_TRUE(checker.collides({0.82, 0, 1, 0}));
  EXPECT_TRUE(checker.collides({1.05, 0, 1, 0}));  // inside the wall
  // Yawed 45 deg the half diagonal 0.269 reaches the wall from 0.75.
  EXPECT_FALSE(checker.collides({0.72, 0, 1, M_PI / 4}));
  EXPECT_TRUE(checker.collides({0.75, 0, 1, M_PI / 4}));
  EXPECT_GE(checker.firstCollidingTriangle({1.05, 0, 1, 0}), 0);
  EXPECT_THROW(checker.collides({NAN, 0, 1, 0}), std::invalid_argument);
  EXPECT_THROW(CollisionChecker(caster, {0.38, -1, 0.24}), std::invalid_argument);
}

}  // namespace
}  // namespace swap::sim
