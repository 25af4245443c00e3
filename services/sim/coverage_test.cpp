#include "sim/coverage.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swap::sim {
namespace {

using test::addSquareFacingX;
using test::addTriangle;

constexpr double kDeg = M_PI / 180.0;

// Camera at `eye` looking along `forward` (no roll; z up unless forward is vertical).
Eigen::Isometry3d lookAlong(const Eigen::Vector3d& eye, const Eigen::Vector3d& forward) {
  const Eigen::Vector3d x = forward.normalized();
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(x);
  if (y.norm() < 1e-9) y = Eigen::Vector3d::UnitY();
  y.normalize();
  const Eigen::Vector3d z = x.cross(y);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = eye;
  return t;
}

// A tiny semantic triangle centred exactly at the origin, facing +x, plus the pieces to test it.
struct TinyTarget {
  World world;
  CameraModel camera{CameraParams{}};
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<CoverageTracker> tracker;

  explicit TinyTarget(bool with_occluder = false) {
    const double s = 0.01;  // centroid of (0,-s,-s), (0,2s,-s), (0,-s,2s) is the origin
    addTriangle(world, {0, -s, -s}, {0, 2 * s, -s}, {0, -s, 2 * s}, 1);
    if (with_occluder) addSquareFacingX(world, 0.3, 0.2, 0.0, 0);  // non-semantic plate in front
    caster = std::make_unique<RayCaster>(world.soup);
    tracker = std::make_unique<CoverageTracker>(world, *caster, camera, CoverageParams{1.0, 45.0, 0.01});
  }
  bool seenFrom(const Eigen::Vector3d& eye) const {
    return !tracker->visibleElements(lookAlong(eye, -eye)).empty();
  }
};

TEST(Camera, LmaxFromRminMatchesTheFootprintFormula) {
  const CameraModel cam{CameraParams{}};
  // W H / (4 tan60 tan45 1e4 r_min) = 1280*960 / (4*1.7320508*1*1e4*20.67)
  const double expected = std::sqrt(1280.0 * 960.0 / (4.0 * std::tan(60 * kDeg) * 1e4 * 20.67));
  EXPECT_NEAR(cam.lMax(), expected, 1e-12);
  EXPECT_NEAR(cam.lMax(), 0.9264, 1e-3);
  EXPECT_NEAR(cam.resolutionAt(cam.lMax()), 20.67, 1e-9);
  CameraParams low;
  low.r_min_px_per_cm2 = 0.001;  // would allow ~130 m: capped by the 7 m range
  EXPECT_DOUBLE_EQ(CameraModel(low).lMax(), 7.0);
  CameraParams bad;
  bad.image_width_px = 0;
  EXPECT_THROW(CameraModel{bad}, std::invalid_argument);
}

TEST(Camera, GimbalPitchTiltsTheOpticalAxis) {
  const CameraModel cam{CameraParams{}};
  const Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d down = cam.cameraPose(body, -M_PI / 2).linear() * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(down.isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  const Eigen::Vector3d up30 = cam.cameraPose(body, M_PI / 6).linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(up30.z(), 0.5, 1e-12);
  EXPECT_TRUE(cam.inFrustum(cam.cameraPose(body, -M_PI / 2), {0.1, 0, -2}));
  EXPECT_FALSE(cam.inFrustum(cam.cameraPose(body, 0), {0.1, 0, -2}));
}

TEST(Coverage, PlaneSeenHeadOnIsFullyCovered) {
  World w;
  addSquareFacingX(w, 0.0, 0.5, 0.0, 3);
  const RayCaster caster(w.soup);
  const CameraModel cam{CameraParams{}};
  CoverageTracker tracker(w, caster, cam, CoverageParams{0.001, 45.0, 0.01});
  EXPECT_NEAR(tracker.totalArea(), 0.25, 1e-12);
  EXPECT_GT(tracker.elements().size(), 200u);
  for (const auto& e : tracker.elements()) EXPECT_LE(e.area_m2, 0.001 + 1e-12);
  EXPECT_DOUBLE_EQ(tracker.coveredFraction(), 0.0);
  // 0.6 m in front: corners at 0.70 m (< l_max 0.926) and 30 deg off the normal.
  const size_t fresh = tracker.observe(lookAlong({0.6, 0, 0}, {-1, 0, 0}));
  EXPECT_EQ(fresh, tracker.elements().size());
  EXPECT_NEAR(tracker.coveredFraction(), 1.0, 1e-12);
  EXPECT_NEAR(tracker.perSemantic().at(3).fraction(), 1.0, 1e-12);
  EXPECT_EQ(tracker.observe(lookAlong({0.6, 0, 0}, {-1, 0, 0})), 0u);  // nothing new the second time
  tracker.reset();
  EXPECT_DOUBLE_EQ(tracker.coveredFraction(), 0.0);
}

TEST(Coverage, AFullySeenSemanticIsNeverAboveOne) {
  // Seen and total sum the same areas in different orders; a CI run reported 100.00000000000003 %.
  const double a = 0.1, b = 0.2, c = 0.3;
  const SemanticCoverage s{a + (b + c), (a + b) + c};  // total, seen
  ASSERT_GT(s.seen_area_m2, s.total_area_m2);          // the rounding this test is about
  EXPECT_EQ(s.fraction(), 1.0);
}

TEST(Coverage, PlaneSeenFromBehindIsNotCovered) {
  World w;
  addSquareFacingX(w, 0.0, 0.5, 0.0, 3);
  const RayCaster caster(w.soup);
  const CameraModel cam{CameraParams{}};
  CoverageTracker tracker(w, caster, cam);
  tracker.observe(lookAlong({-0.6, 0, 0}, {1, 0, 0}));
  EXPECT_DOUBLE_EQ(tracker.coveredFraction(), 0.0);
}

TEST(Coverage, IncidenceAngle44IsSeen46IsNot) {
  const TinyTarget t;
  const double d = 0.5;
  for (double deg : {44.0, 46.0}) {
    const double a = deg * kDeg;
    const Eigen::Vector3d horizontal(d * std::cos(a), d * std::sin(a), 0.0);
    const Eigen::Vector3d vertical(d * std::cos(a), 0.0, d * std::sin(a));
    EXPECT_EQ(t.seenFrom(horizontal), deg < 45.0) << deg;
    EXPECT_EQ(t.seenFrom(vertical), deg < 45.0) << deg;
  }
}

TEST(Coverage, BeyondLmaxIsNotSeen) {
  const TinyTarget t;
  const double l = t.camera.lMax();
  EXPECT_TRUE(t.seenFrom({l - 0.01, 0, 0}));
  EXPECT_FALSE(t.seenFrom({l + 0.01, 0, 0}));
}

TEST(Coverage, BehindAnOccluderIsNotSeen) {
  const TinyTarget open;
  const TinyTarget blocked(/*with_occluder=*/true);
  EXPECT_TRUE(open.seenFrom({0.6, 0, 0}));
  EXPECT_FALSE(blocked.seenFrom({0.6, 0, 0}));
  // Looking past the plate's edge at 40 deg it is visible again.
  const double a = 40 * kDeg;
  EXPECT_TRUE(blocked.seenFrom({0.6 * std::cos(a), 0.6 * std::sin(a), 0}));
  // The occluder is not a semantic: it adds nothing to the total.
  EXPECT_NEAR(blocked.tracker->totalArea(), open.tracker->totalArea(), 1e-15);
}

TEST(Coverage, OutsideTheFrustumIsNotSeen) {
  const TinyTarget t;
  const Eigen::Vector3d eye(0.5, 0, 0);
  // Head-on position, camera turned away: horizontal half FOV 60 deg, vertical 45 deg.
  auto turned = [&](double yaw_deg, double pitch_deg) {
    Eigen::Isometry3d pose = lookAlong(eye, {-1, 0, 0});
    pose.linear() = pose.linear() * Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY());
    return !t.tracker->visibleElements(pose).empty();
  };
  EXPECT_TRUE(turned(59, 0));
  EXPECT_FALSE(turned(61, 0));
  EXPECT_TRUE(turned(-59, 0));
  EXPECT_FALSE(turned(-61, 0));
  EXPECT_TRUE(turned(0, 44));
  EXPECT_FALSE(turned(0, 46));
  EXPECT_FALSE(turned(180, 0));  // looking away
}

TEST(Coverage, HalfHiddenPlaneIsHalfCoveredPerSemantic) {
  World w;
  addSquareFacingX(w, 0.0, 0.5, 0.0, 1);
  addSquareFacingX(w, 0.0, 0.5, 3.0, 2);  // far away, never seen
  // Occluder covering z < 0 of semantic 1 as seen from straight in front (a tall thin plate).
  test::addTriangle(w, {0.3, -1, -1}, {0.3, 1, -1}, {0.3, 1, 0}, 0);
  test::addTriangle(w, {0.3, -1, -1}, {0.3, 1, 0}, {0.3, -1, 0}, 0);
  const RayCaster caster(w.soup);
  const CameraModel cam{CameraParams{}};
  CoverageTracker tracker(w, caster, cam, CoverageParams{0.0005, 45.0, 0.01});
  tracker.observe(lookAlong({0.6, 0, 0}, {-1, 0, 0}));
  const auto per = tracker.perSemantic();
  // The plate at x=0.3 hides z < 0 from the eye at z=0 exactly (rays to z<0 cross z<0 at x=0.3).
  EXPECT_NEAR(per.at(1).fraction(), 0.5, 0.03);
  EXPECT_DOUBLE_EQ(per.at(2).fraction(), 0.0);
  EXPECT_NEAR(tracker.coveredFraction(), 0.25, 0.015);
}

TEST(Coverage, SubdivisionKeepsAreaAndWinding) {
  std::vector<std::array<Eigen::Vector3d, 3>> pieces;
  const Eigen::Vector3d a(0, 0, 0), b(3, 0, 0), c(0, 2, 0);
  subdivideTriangle(a, b, c, 0.01, pieces);
  double area = 0.0;
  for (const auto& p : pieces) {
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    EXPECT_GT(n.z(), 0.0);
    EXPECT_LE(0.5 * n.norm(), 0.01 + 1e-12);
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 3.0, 1e-9);
}

}  // namespace
}  // namespace swap::sim
