#include "sim/lidar.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swap::sim {
namespace {

// A semantic box (id 7) whose near face is at x = 4.5, and a plain wall (id 0) at y = -3.
World knownWorld() {
  return test::worldFromYaml(R"(
bounds: {min: [-10, -10, -10], max: [10, 10, 10]}
start: {x: 0, y: 0, z: 0}
objects:
  - name: target
    semantic: 7
    class: vessel
    transform: {translation: [5, 0, 0]}
    box: {size: [1, 2, 2]}
  - name: wall
    transform: {translation: [0, -3.25, 0]}
    box: {size: [20, 0.5, 4]}
)");
}

TEST(Lidar, HitsKnownBoxAtKnownRangesWithSemanticIds) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  LidarParams p;
  p.channels = 1;               // one ray plane, level whatever the vertical FOV
  p.points_per_revolution = 4;  // azimuths -180, -90, 0, 90 deg
  p.max_range_m = 20.0;
  const Lidar lidar(caster, p);
  const SegmentedScan s = lidar.scan(Eigen::Isometry3d::Identity(), 0, 1.5);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_DOUBLE_EQ(s.stamp, 1.5);
  // az 0: the box face at x = 4.5.
  EXPECT_EQ(s.no_return[2], 0);
  EXPECT_NEAR(s.points[2].x(), 4.5, 1e-5);
  EXPECT_NEAR(s.points[2].y(), 0.0, 1e-5);
  EXPECT_EQ(s.semantic_ids[2], 7);
  // az -90: the wall's face at y = -3, not a semantic.
  EXPECT_EQ(s.no_return[1], 0);
  EXPECT_NEAR(s.points[1].y(), -3.0, 1e-5);
  EXPECT_EQ(s.semantic_ids[1], 0);
  // az 180 and +90: nothing, reported at max range as no-return.
  for (int i : {0, 3}) {
    EXPECT_EQ(s.no_return[i], 1);
    EXPECT_EQ(s.semantic_ids[i], 0);
    EXPECT_NEAR(s.points[i].norm(), 20.0, 1e-4);
  }
  EXPECT_EQ(s.returnCount(), 2u);
}

TEST(Lidar, PoseAndMountMoveTheRays) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  LidarParams p;
  p.channels = 1;
  p.points_per_revolution = 4;
  p.mount.translation() = Eigen::Vector3d(0.5, 0, 0);  // sensor 0.5 m ahead of the body centre
  const Lidar lidar(caster, p);
  // Body at (1, 0, 0) yawed +90 deg: sensor at (1, 0.5, 0); its az -90 ray points along world +x.
  const Pose4 body{1.0, 0.0, 0.0, M_PI / 2};
  const SegmentedScan s = lidar.scan(body.toIsometry());
  EXPECT_NEAR(s.sensor_pose.translation().y(), 0.5, 1e-12);
  EXPECT_EQ(s.semantic_ids[1], 7);
  EXPECT_NEAR(s.points[1].x(), 4.5, 1e-5);
  EXPECT_NEAR(s.points[1].y(), 0.5, 1e-5);
}

TEST(Lidar, FullScanGeometryAndDeterministicNoise) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  LidarParams p;  // 64 x 1024, 360 x 90
  p.range_noise_sigma_m = 0.02;
  p.seed = 42;
  const Lidar lidar(caster, p);
  ASSERT_EQ(lidar.rayCount(), 64u * 1024u);
  // Elevations span exactly +-45 deg; azimuths do not repeat -180 at +180.
  EXPECT_NEAR(std::asin(lidar.directions().front().z()), -M_PI / 4, 1e-6);
  EXPECT_NEAR(std::asin(lidar.directions().back().z()), M_PI / 4, 1e-6);
  EXPECT_NEAR(std::atan2(lidar.directions()[1023].y(), lidar.directions()[1023].x()), M_PI - 2 * M_PI / 1024, 1e-6);

  const SegmentedScan a = lidar.scan(Eigen::Isometry3d::Identity(), 5, 0.0, 1);
  const SegmentedScan b = lidar.scan(Eigen::Isometry3d::Identity(), 5, 0.0, 2);  // other thread count
  const SegmentedScan c = lidar.scan(Eigen::Isometry3d::Identity(), 6);
  ASSERT_EQ(a.size(), b.size());
  size_t differ_c = 0;
  double sum = 0, sum2 = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.points[i], b.points[i]);
    differ_c += a.points[i] != c.points[i];
    // Noise statistics on the box face x = 4.5 (semantic 7).
    if (a.semantic_ids[i] == 7 && std::abs(lidar.directions()[i].x()) > 0.999) {
      const double range = a.points[i].norm();
      const double true_range = 4.5 / lidar.directions()[i].x();
      sum += range - true_range;
      sum2 += (range - true_range) * (range - true_range);
      ++n;
    }
  }
  EXPECT_GT(differ_c, a.returnCount() / 2);  // a different seq gives different noise
  ASSERT_GT(n, 20u);
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(sd, 0.02, 0.01);
}

TEST(Lidar, InvalidParamsAndPosesAreRefused) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  LidarParams p;
  p.channels = 0;
  EXPECT_THROW(Lidar(caster, p), std::invalid_argument);
  p = LidarParams{};
  p.max_range_m = std::nan("");
  EXPECT_THROW(Lidar(caster, p), std::invalid_argument);
  const Lidar ok(caster, LidarParams{});
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = INFINITY;
  EXPECT_THROW(ok.scan(bad), std::invalid_argument);
}

TEST(RayCaster, InvalidRaysMissAndBatchesMatchSingles) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  EXPECT_FALSE(caster.cast({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(NAN, 0, 0), 10.0f}).hit);
  EXPECT_FALSE(caster.cast({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0, 0, 0), 10.0f}).hit);
  const RayHit h = caster.cast({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), 10.0f});
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 4.5f, 1e-5f);
  EXPECT_NEAR(h.normal.x(), -1.0f, 1e-6f);  // outward normal of the box's -x face
  EXPECT_FALSE(caster.cast({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), 4.0f}).hit);  // short range
  EXPECT_TRUE(caster.occluded({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), 5.0f}));
  EXPECT_FALSE(caster.occluded({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), 4.4f}));
  EXPECT_THROW(RayCaster(TriangleSoup{}), std::invalid_argument);
}

}  // namespace
}  // namespace swap::sim
