#include "sim/lidar.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "test_util.hpp"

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
  p.sensor.channels = 1;  // one ray plane, level whatever the vertical FOV
  p.sensor.columns = 4;   // azimuths -180, -90, 0, 90 deg
  p.sensor.max_range_m = 20.0;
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
  p.sensor.channels = 1;
  p.sensor.columns = 4;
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
  p.sensor.noise.sigma_m = 0.02;
  p.seed = 42;
  const Lidar lidar(caster, p);
  ASSERT_EQ(lidar.rayCount(), 64u * 1024u);
  const auto dirs = lidar.directions();
  // Elevations span exactly +-45 deg; azimuths do not repeat -180 at +180.
  EXPECT_NEAR(std::asin(dirs.front().z()), -M_PI / 4, 1e-6);
  EXPECT_NEAR(std::asin(dirs.back().z()), M_PI / 4, 1e-6);
  EXPECT_NEAR(std::atan2(dirs[1023].y(), dirs[1023].x()), M_PI - 2 * M_PI / 1024, 1e-6);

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
    if (a.semantic_ids[i] == 7 && std::abs(dirs[i].x()) > 0.999) {
      const double range = a.points[i].norm();
      const double true_range = 4.5 / dirs[i].x();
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

// Per preset: the simulated frame has the sensor's published geometry.
TEST(Lidar, SpinningPresetsHaveTheirBeamsAndVerticalAngles) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  struct Expect {
    const char* name;
    int beams;
    double lo, hi;
  };
  for (const Expect e :
       {Expect{"os0-128", 128, -45, 45}, Expect{"os1-64", 64, -22.5, 22.5}, Expect{"vlp-16", 16, -15, 15}}) {
    LidarParams p;
    p.sensor = sensor::loadRangeSensor(e.name);
    const Lidar lidar(caster, p);
    const auto dirs = lidar.directions();
    std::set<long> elevations;  // in 0.01 deg
    for (const auto& d : dirs) elevations.insert(std::lround(std::asin(d.z()) * 180 / M_PI * 100));
    EXPECT_EQ(elevations.size(), size_t(e.beams)) << e.name;
    EXPECT_NEAR(*elevations.begin() / 100.0, e.lo, 0.01) << e.name;
    EXPECT_NEAR(*elevations.rbegin() / 100.0, e.hi, 0.01) << e.name;
    EXPECT_EQ(dirs.size(), size_t(e.beams) * size_t(p.sensor.columns)) << e.name;
    // A frame from inside a closed room returns every ray.
    const auto scan = lidar.scan(Eigen::Isometry3d::Identity(), 0, 0.0, 1);
    EXPECT_LE(scan.size(), dirs.size());
    EXPECT_GT(scan.size(), dirs.size() * 9 / 10) << e.name;  // 1 % dropout, grazing rays and no-returns kept
  }
  // VLP-16: beams 2 deg apart.
  LidarParams p;
  p.sensor = sensor::loadRangeSensor("vlp-16");
  const auto dirs = Lidar(caster, p).directions();
  const int cols = p.sensor.columns;
  EXPECT_NEAR((std::asin(dirs[size_t(cols)].z()) - std::asin(dirs[0].z())) * 180 / M_PI, 2.0, 1e-4);
}

TEST(Lidar, RosetteFillsItsFieldOfViewAsFramesAccumulate) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  LidarParams p;
  p.sensor = sensor::loadRangeSensor("mid-360");
  const Lidar lidar(caster, p);
  ASSERT_EQ(lidar.rayCount(), 20000u);
  // Cells of equal solid angle over 360 x 59 deg: azimuth steps and steps of sin(elevation).
  const double z_lo = std::sin(-7 * M_PI / 180), z_hi = std::sin(52 * M_PI / 180);
  auto coverage = [&](int frames, int az_cells, int z_cells) {
    std::vector<uint8_t> hit(size_t(az_cells) * z_cells, 0);
    for (int f = 0; f < frames; ++f)
      for (const auto& d : lidar.directions(uint64_t(f))) {
        const double el = std::asin(d.z()) * 180 / M_PI;
        EXPECT_GE(el, -7 - 1e-3);
        EXPECT_LE(el, 52 + 1e-3);
        const int a = std::min(az_cells - 1, int((std::atan2(d.y(), d.x()) + M_PI) / (2 * M_PI) * az_cells));
        const int z = std::clamp(int((d.z() - z_lo) / (z_hi - z_lo) * z_cells), 0, z_cells - 1);
        hit[size_t(z) * az_cells + a] = 1;
      }
    return std::count(hit.begin(), hit.end(), 1) / double(hit.size());
  };
  // One frame (0.1 s) covers 2 x 2 deg cells (as many cells as a quarter of its points) all but
  // entirely; 1 x 1 deg cells (more cells than points) fill as the frames add up: non-repetitive.
  EXPECT_GT(coverage(1, 180, 5000 / 180), 0.99);
  const double one = coverage(1, 360, 59), ten = coverage(10, 360, 59);
  EXPECT_GT(one, 0.6);
  EXPECT_LT(one, 0.95);
  EXPECT_GT(ten, 0.999);
  EXPECT_NE(lidar.directions(0), lidar.directions(1));  // every frame its own pattern
}

TEST(Lidar, DepthCameraIsAPinholeImage) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  LidarParams p;
  p.sensor = sensor::loadRangeSensor("d455");
  const Lidar lidar(caster, p);
  const auto dirs = lidar.directions();
  ASSERT_EQ(dirs.size(), 212u * 120u);  // every 4th row and column of 848 x 480
  double max_az = 0, max_el = 0;
  for (const auto& d : dirs) {
    EXPECT_GT(d.x(), 0);  // all forward
    max_az = std::max(max_az, double(std::abs(std::atan2(d.y(), d.x()))));
    max_el = std::max(max_el, double(std::abs(std::atan2(d.z(), d.x()))));  // in the image's vertical plane
  }
  EXPECT_NEAR(max_az * 180 / M_PI, 43.5, 0.3);  // half of 87 deg, to the outermost cast pixel's centre
  EXPECT_NEAR(max_el * 180 / M_PI, 29.0, 0.3);
  // The box's near face at 4.5 m, within 0.4-6 m: seen, with depth noise of 0.005 r^2 (10 cm).
  const auto scan = lidar.scan(Eigen::Isometry3d::Identity(), 3, 0.0, 1);
  size_t box = 0;
  for (size_t i = 0; i < scan.size(); ++i) box += scan.semantic_ids[i] == 7;
  EXPECT_GT(box, 100u);
}

TEST(Lidar, NoiseDropsMixesAndMislabelsAsConfigured) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  LidarParams clean;
  clean.sensor.max_range_m = 20;
  const Lidar ideal(caster, clean, {7, 9});
  const auto truth = ideal.scan(Eigen::Isometry3d::Identity(), 1, 0.0, 1);
  size_t semantic = 0;
  for (auto id : truth.semantic_ids) semantic += id == 7;
  ASSERT_GT(semantic, 500u);

  LidarParams p = clean;
  p.sensor.noise.dropout = 0.1;
  p.sensor.noise.unlabelled = 0.2;
  p.sensor.noise.mislabelled = 0.1;
  const Lidar noisy(caster, p, {7, 9});
  const auto s = noisy.scan(Eigen::Isometry3d::Identity(), 1, 0.0, 1);
  const double kept = double(s.returnCount()) / truth.returnCount();
  EXPECT_NEAR(kept, 0.9, 0.02);
  EXPECT_EQ(s.size() - s.returnCount(), truth.size() - truth.returnCount());  // no-returns are never dropped
  size_t as7 = 0, as9 = 0;
  for (auto id : s.semantic_ids) as7 += id == 7, as9 += id == 9;
  EXPECT_NEAR(as7 / (0.9 * semantic), 0.7, 0.05);
  EXPECT_NEAR(as9 / (0.9 * semantic), 0.1, 0.03);                                    // the other semantic's label
  EXPECT_EQ(noisy.scan(Eigen::Isometry3d::Identity(), 1, 0.0, 2).points, s.points);  // reproducible

  // Mixed pixels: from above the box (y = 4) its side edges at x = 4.5 and 5.5 have the wall 4 m
  // behind them; the returns there land in between.
  LidarParams m = clean;
  m.sensor.noise.mixed_pixels = 1.0;
  m.sensor.noise.edge_jump_m = 0.5;
  Eigen::Isometry3d above = Eigen::Isometry3d::Identity();
  above.translation() = Eigen::Vector3d(5, 4, 0);
  const auto edge_truth = ideal.scan(above, 1, 0.0, 1);
  const auto mixed = Lidar(caster, m, {7}).scan(above, 1, 0.0, 1);
  ASSERT_EQ(mixed.size(), edge_truth.size());
  size_t moved = 0, floating = 0;
  for (size_t i = 0; i < mixed.size(); ++i) {
    if (mixed.no_return[i]) continue;
    const float d = (mixed.points[i] - edge_truth.points[i]).norm();
    moved += d > 1e-4f;
    floating += d > 0.1f;
  }
  EXPECT_GT(floating, 0u);
  EXPECT_LT(moved, edge_truth.returnCount() / 20);  // only the edges' returns
  // Grazing: the wall at y = -3 seen along it; returns beyond 60 deg of incidence go.
  LidarParams g = clean;
  g.sensor.noise.grazing_limit_deg = 60;
  const auto grazing = Lidar(caster, g).scan(Eigen::Isometry3d::Identity(), 1, 0.0, 1);
  size_t wall_truth = 0, wall = 0;
  for (size_t i = 0; i < truth.size(); ++i)
    wall_truth += !truth.no_return[i] && std::abs(truth.points[i].y() + 3) < 1e-3;
  for (size_t i = 0; i < grazing.size(); ++i) {
    if (grazing.no_return[i] || std::abs(grazing.points[i].y() + 3) > 1e-3) continue;
    ++wall;
    const Eigen::Vector3f d = grazing.points[i].normalized();
    EXPECT_LE(std::acos(std::abs(d.y())) * 180 / M_PI, 60.01);
  }
  EXPECT_LT(wall, wall_truth);
  EXPECT_GT(wall, 0u);
}

TEST(Lidar, InvalidParamsAndPosesAreRefused) {
  const World w = knownWorld();
  const RayCaster caster(w.soup);
  LidarParams p;
  p.sensor.channels = 0;
  EXPECT_THROW(Lidar(caster, p), std::invalid_argument);
  p = LidarParams{};
  p.sensor.max_range_m = std::nan("");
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
