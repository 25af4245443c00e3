#include "meshing/coverage.hpp"

#include "meshing/semantic_mesher.hpp"
#include "meshing/test_shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swap::meshing {
namespace {

constexpr float kDeg = static_cast<float>(M_PI / 180.0);

// A 0.2 m square in the plane x = 0, normal +x, centred at the origin (two faces).
Mesh squareFacingPlusX(float x = 0.0f, float half = 0.1f) {
  Mesh mesh;
  mesh.vertices = {{x, -half, -half}, {x, half, -half}, {x, half, half}, {x, -half, half}};
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  computeFaceNormals(mesh);
  return mesh;
}

// Camera at `distance` from the origin, `angle` off the +x normal in the xy-plane, looking at the origin.
CameraView lookingAtOrigin(float distance, float angle_rad, float hfov = 120 * kDeg, float vfov = 90 * kDeg) {
  const Eigen::Vector3f position = distance * Eigen::Vector3f(std::cos(angle_rad), std::sin(angle_rad), 0.0f);
  const float yaw = std::atan2(-position.y(), -position.x());
  return CameraView::fromYawPitch(position, yaw, 0.0f, hfov, vfov, 10.0f);
}

CoverageParams params7m() {
  CoverageParams params;
  params.l_max_m = 7.0f;
  params.theta_i_max_rad = 45 * kDeg;
  return params;
}

TEST(Coverage, HeadOnInsideRangeIsInspected) {
  const Mesh mesh = squareFacingPlusX();
  ASSERT_GT(mesh.face_normals[0].x(), 0.99f);
  const CameraView view = lookingAtOrigin(3.0f, 0.0f);
  EXPECT_EQ(evaluateFace(mesh, 0, view, params7m(), nullptr, nullptr), FaceVisibility::kInspected);
  FaceCoverage coverage;
  const ViewMarkResult r = markView(mesh, view, params7m(), nullptr, nullptr, coverage);
  EXPECT_EQ(r.newly_inspected, 2u);
  EXPECT_EQ(coverage.inspectedCount(), 2u);
  EXPECT_NEAR(coverage.best_distance_m[0], (view.position - mesh.faceCentroid(0)).norm(), 1e-5f);
  EXPECT_NEAR(coverage.inspectedAreaFraction(mesh), 1.0, 1e-9);
}

TEST(Coverage, ViewingAngleLimit) {
  const Mesh mesh = squareFacingPlusX();
  // Centroids are 0.033 m off the origin, so the angle at the face differs from the camera
  // bearing by < 1 deg at 3 m: 40 / 50 deg stay clearly on their side of 45 deg.
  EXPECT_EQ(evaluateFace(mesh, 0, lookingAtOrigin(3.0f, 40 * kDeg), params7m(), nullptr, nullptr),
            FaceVisibility::kInspected);
  EXPECT_EQ(evaluateFace(mesh, 0, lookingAtOrigin(3.0f, 50 * kDeg), params7m(), nullptr, nullptr),
            FaceVisibility::kGrazingAngle);
  EXPECT_EQ(evaluateFace(mesh, 0, lookingAtOrigin(3.0f, 120 * kDeg), params7m(), nullptr, nullptr),
            FaceVisibility::kBackFacing);
}

TEST(Coverage, DistanceLimitIsTheSmallerOfLmaxAndRange) {
  const Mesh mesh = squareFacingPlusX();
  EXPECT_EQ(evaluateFace(mesh, 0, lookingAtOrigin(6.9f, 0), params7m(), nullptr, nullptr), FaceVisibility::kInspected);
  EXPECT_EQ(evaluateFace(mesh, 0, lookingAtOrigin(7.2f, 0), params7m(), nullptr, nullptr), FaceVisibility::kTooFar);
  CameraView short_range = lookingAtOrigin(5.0f, 0);
  short_range.max_range_m = 4.0f;
  EXPECT_EQ(evaluateFace(mesh, 0, short_range, params7m(), nullptr, nullptr), FaceVisibility::kTooFar);
}

TEST(Coverage, FrustumLimits) {
  const Mesh mesh = squareFacingPlusX();
  // Head-on position, but the camera turned 70 deg away: outside the 60 deg half hfov.
  CameraView turned = lookingAtOrigin(3.0f, 0.0f);
  turned = CameraView::fromYawPitch(turned.position, static_cast<float>(M_PI) + 70 * kDeg, 0.0f, 120 * kDeg, 90 * kDeg, 10);
  EXPECT_EQ(evaluateFace(mesh, 0, turned, params7m(), nullptr, nullptr), FaceVisibility::kOutsideFrustum);
  // Turned 50 deg: still inside the horizontal fov (angle to the face is measured at the face, 0 deg).
  turned = CameraView::fromYawPitch(turned.position, static_cast<float>(M_PI) + 50 * kDeg, 0.0f, 120 * kDeg, 90 * kDeg, 10);
  EXPECT_EQ(evaluateFace(mesh, 0, turned, params7m(), nullptr, nullptr), FaceVisibility::kInspected);
  // Pitched 50 deg down: outside the 45 deg half vfov.
  turned = CameraView::fromYawPitch(turned.position, static_cast<float>(M_PI), 50 * kDeg, 120 * kDeg, 90 * kDeg, 10);
  EXPECT_EQ(evaluateFace(mesh, 0, turned, params7m(), nullptr, nullptr), FaceVisibility::kOutsideFrustum);
  // Looking away entirely.
  turned = CameraView::fromYawPitch(turned.position, 0.0f, 0.0f, 120 * kDeg, 90 * kDeg, 10);
  EXPECT_EQ(evaluateFace(mesh, 0, turned, params7m(), nullptr, nullptr), FaceVisibility::kBehindCamera);
}

TEST(Coverage, OccludedByOwnMeshAndByExternalOccluder) {
  // The target square at x = 0 plus a blocking square at x = 1.5 between it and the camera.
  Mesh mesh = squareFacingPlusX(0.0f, 0.1f);
  const Mesh blocker = squareFacingPlusX(1.5f, 0.5f);
  for (const Face& f : blocker.faces) mesh.faces.push_back({f[0] + 4, f[1] + 4, f[2] + 4});
  mesh.vertices.insert(mesh.vertices.end(), blocker.vertices.begin(), blocker.vertices.end());
  computeFaceNormals(mesh);
  const MeshOccluder occluder(mesh);
  const CameraView view = lookingAtOrigin(3.0f, 0.0f);
  EXPECT_EQ(evaluateFace(mesh, 0, view, params7m(), &occluder, nullptr), FaceVisibility::kOccluded);
  EXPECT_EQ(evaluateFace(mesh, 4 / 2 + 0, view, params7m(), &occluder, nullptr), FaceVisibility::kInspected);  // blocker itself
  EXPECT_EQ(evaluateFace(mesh, 0, view, params7m(), nullptr, nullptr), FaceVisibility::kInspected);
  FaceCoverage coverage;
  const ViewMarkResult r = markView(mesh, view, params7m(), &occluder, nullptr, coverage);
  EXPECT_EQ(r.occluded, 2u);
  EXPECT_EQ(coverage.inspected[0], 0u);
  EXPECT_EQ(coverage.inspected[2], 1u);

  // External occluder: asked about the segment ending margin short of the centroid.
  const Mesh target = squareFacingPlusX();
  Eigen::Vector3f asked_to = Eigen::Vector3f::Zero();
  CallbackOccluder wall([&](const Eigen::Vector3f&, const Eigen::Vector3f& to) {
    asked_to = to;
    return true;
  });
  EXPECT_EQ(evaluateFace(target, 0, view, params7m(), nullptr, &wall), FaceVisibility::kOccluded);
  EXPECT_NEAR((asked_to - target.faceCentroid(0)).norm(), params7m().external_occluder_margin_m, 1e-4f);
  CallbackOccluder clear([](const Eigen::Vector3f&, const Eigen::Vector3f&) { return false; });
  EXPECT_EQ(evaluateFace(target, 0, view, params7m(), nullptr, &clear), FaceVisibility::kInspected);
}

TEST(Coverage, MeshOccluderSegmentQueries) {
  const Mesh wall = squareFacingPlusX(0.0f, 1.0f);
  const MeshOccluder occluder(wall);
  EXPECT_TRUE(occluder.blocked({1, 0.2f, 0.3f}, {-1, 0.2f, 0.3f}));
  EXPECT_FALSE(occluder.blocked({1, 0.2f, 0.3f}, {0.5f, 0.2f, 0.3f}));   // stops short
  EXPECT_FALSE(occluder.blocked({1, 3.0f, 0.3f}, {-1, 3.0f, 0.3f}));     // passes beside
  EXPECT_FALSE(occluder.blocked({1, 0.2f, 0.3f}, {1, 0.5f, 0.3f}));      // parallel
  EXPECT_EQ(occluder.faceCount(), 2u);
}

TEST(Coverage, KeepsTheClosestViewingDistance) {
  const Mesh mesh = squareFacingPlusX();
  FaceCoverage coverage;
  markView(mesh, lookingAtOrigin(5.0f, 0), params7m(), nullptr, nullptr, coverage);
  const ViewMarkResult closer = markView(mesh, lookingAtOrigin(3.0f, 0), params7m(), nullptr, nullptr, coverage);
  EXPECT_EQ(closer.newly_inspected, 0u);
  EXPECT_EQ(closer.improved_distance, 2u);
  markView(mesh, lookingAtOrigin(6.0f, 0), params7m(), nullptr, nullptr, coverage);
  EXPECT_NEAR(coverage.best_distance_m[0], 3.0f, 0.05f);
}

TEST(Coverage, RejectsBadViewsAndParams) {
  const Mesh mesh = squareFacingPlusX();
  FaceCoverage coverage;
  CameraView bad = lookingAtOrigin(3.0f, 0);
  bad.hfov_rad = 0.0f;
  EXPECT_THROW(markView(mesh, bad, params7m(), nullptr, nullptr, coverage), std::invalid_argument);
  bad = lookingAtOrigin(3.0f, 0);
  bad.position.x() = std::nanf("");
  EXPECT_THROW(markView(mesh, bad, params7m(), nullptr, nullptr, coverage), std::invalid_argument);
  CoverageParams p = params7m();
  p.theta_i_max_rad = 2.0f;
  EXPECT_THROW(markView(mesh, lookingAtOrigin(3.0f, 0), p, nullptr, nullptr, coverage), std::invalid_argument);
}

TEST(Coverage, MarksSurviveARemesh) {
  MesherParams params;
  params.meshing.leaf_m = 0.1f;
  SemanticMesher mesher(params);
  const Eigen::Vector3f sensor(6, 0, 0);
  auto feed = [&](unsigned seed) {
    const auto s = testing::sampleSphere({0, 0, 0}, 1.0f, 6000, 0.005f, seed);
    // Each point seen from outside along its normal.
    for (std::size_t i = 0; i < s.points.size(); i += 500) {
      const std::size_t end = std::min(s.points.size(), i + 500);
      for (std::size_t k = i; k < end; ++k) mesher.addPoints(5, {s.points[k]}, s.points[k] + 3.0f * s.normals[k]);
    }
  };
  feed(21);
  ASSERT_EQ(mesher.remesh(5).status, ReconstructionStatus::kOk);
  const CameraView view = CameraView::fromYawPitch(sensor, static_cast<float>(M_PI), 0.0f, 120 * kDeg, 90 * kDeg, 10);
  const ViewMarkResult marked = mesher.markCameraView(5, view);
  ASSERT_GT(marked.newly_inspected, 50u);
  const auto before = mesher.snapshot(5);
  const double fraction_before = before->coverage.inspectedAreaFraction(before->mesh);
  EXPECT_GT(fraction_before, 0.1);
  EXPECT_LT(fraction_before, 0.5);  // only the +x cap faces the camera within 45 deg

  feed(22);  // new data: the mesh changes everywhere
  const RemeshReport report = mesher.remesh(5);
  ASSERT_TRUE(report.mesh_replaced);
  EXPECT_GT(report.transferred_inspected, 0u);
  const auto after = mesher.snapshot(5);
  EXPECT_GT(after->mesh_version, before->mesh_version);
  const double fraction_after = after->coverage.inspectedAreaFraction(after->mesh);
  EXPECT_NEAR(fraction_after, fraction_before, 0.1 * fraction_before);
  for (std::size_t f = 0; f < after->mesh.faces.size(); ++f) {
    if (after->coverage.inspected[f] == 0) continue;
    // Transferred marks stay on the side the camera saw, with a plausible distance.
    ASSERT_GT(after->mesh.faceCentroid(f).x(), 0.5f);
    ASSERT_LE(after->coverage.best_distance_m[f], 7.0f);
  }
}

// A square of side `size` in the plane z = 0 (normal +z) from `origin`, in cells of `cell` (two faces each).
Mesh planeGrid(float size, float cell, Eigen::Vector2f origin = Eigen::Vector2f::Zero()) {
  Mesh mesh;
  const int n = static_cast<int>(std::round(size / cell));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) mesh.vertices.emplace_back(origin.x() + i * cell, origin.y() + j * cell, 0.0f);
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      mesh.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  computeFaceNormals(mesh);
  return mesh;
}

// Marks the faces whose centroid lies at x < x_max, at 2 m.
FaceCoverage inspectedBelowX(const Mesh& mesh, float x_max) {
  FaceCoverage c;
  c.reset(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (mesh.faceCentroid(f).x() < x_max) c.inspected[f] = 1, c.best_distance_m[f] = 2.0f;
  return c;
}

TEST(Coverage, ARetessellationKeepsTheInspectedShareAndPlace) {
  // A remesh may tessellate the same surface coarser or finer: the inspected area stays where it
  // was and as large as it was (a centroid match put fine faces far from every coarse centroid).
  const float tolerance = 0.2f;
  const Mesh coarse = planeGrid(4.0f, 1.0f), fine = planeGrid(4.0f, 0.25f, {0.0f, 0.0f});
  const Mesh shifted = planeGrid(3.5f, 0.5f, {0.25f, 0.25f});
  struct Case {
    const char* name;
    const Mesh& from;
    const Mesh& to;
  };
  for (const Case& c : {Case{"coarse to fine", coarse, fine}, Case{"fine to coarse", fine, coarse},
                        Case{"fine to shifted", fine, shifted}}) {
    const FaceCoverage before = inspectedBelowX(c.from, 2.0f);
    const FaceCoverage after = transferCoverage(c.from, before, c.to, tolerance);
    // Half of every mesh lies at x < 2 (`shifted` covers x, y in [0.25, 3.75]).
    double area = 0, inspected = 0;
    for (std::size_t f = 0; f < c.to.faces.size(); ++f) {
      const Eigen::Vector3f centroid = c.to.faceCentroid(f);
      area += c.to.faceArea(f);
      if (after.inspected[f]) inspected += c.to.faceArea(f);
      if (centroid.x() < 1.7f) {
        EXPECT_TRUE(after.inspected[f]) << c.name << ": face at x = " << centroid.x();
      }
      if (centroid.x() > 2.3f) {
        EXPECT_FALSE(after.inspected[f]) << c.name << ": face at x = " << centroid.x();
      }
      if (after.inspected[f]) {
        EXPECT_FLOAT_EQ(after.best_distance_m[f], 2.0f);
      }
    }
    EXPECT_NEAR(inspected / area, 0.5, 0.05) << c.name;
  }
  // A face over no old surface (beyond the tolerance, or facing the other way) starts uninspected.
  Mesh away = planeGrid(4.0f, 1.0f);
  for (auto& v : away.vertices) v.z() += 0.5f;
  computeFaceNormals(away);
  EXPECT_EQ(transferCoverage(fine, inspectedBelowX(fine, 2.0f), away, tolerance).inspectedCount(), 0u);
  Mesh flipped = coarse;
  for (auto& f : flipped.faces) std::swap(f[1], f[2]);
  computeFaceNormals(flipped);
  EXPECT_EQ(transferCoverage(fine, inspectedBelowX(fine, 2.0f), flipped, tolerance).inspectedCount(), 0u);
}

TEST(Coverage, RestoredMarksGoOntoTheNextMesh) {
  MesherParams params;
  params.meshing.leaf_m = 0.1f;
  const auto s = testing::sampleSphere({0, 0, 0}, 1.0f, 6000, 0.005f, 21);
  OrientedCloud cloud;
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    cloud.points.push_back(s.points[k]);
    cloud.view_dirs.push_back(s.normals[k]);
  }
  SemanticMesher first(params);
  first.addOrientedPoints(5, cloud);
  ASSERT_EQ(first.remesh(5).status, ReconstructionStatus::kOk);
  const CameraView view = CameraView::fromYawPitch({6, 0, 0}, static_cast<float>(M_PI), 0.0f, 120 * kDeg, 90 * kDeg, 10);
  ASSERT_GT(first.markCameraView(5, view).newly_inspected, 50u);
  const auto saved = first.snapshot(5);

  // A restarted service: the same cloud (from its journal), the marks from the saved mesh.
  SemanticMesher second(params);
  second.addOrientedPoints(5, cloud);
  EXPECT_THROW(second.restoreMarks(5, saved->mesh, FaceCoverage{}), std::invalid_argument);
  second.restoreMarks(5, saved->mesh, saved->coverage);
  const RemeshReport report = second.remesh(5);
  ASSERT_TRUE(report.mesh_replaced);
  const auto restored = second.snapshot(5);
  EXPECT_NEAR(restored->coverage.inspectedAreaFraction(restored->mesh),
              saved->coverage.inspectedAreaFraction(saved->mesh), 0.02);
}

}  // namespace
}  // namespace swap::meshing
