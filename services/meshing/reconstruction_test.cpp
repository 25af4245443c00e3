#include "meshing/semantic_mesher.hpp"

#include "core/geometry.hpp"
#include "core/params.hpp"
#include "meshing/test_shapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

namespace swap::meshing {
namespace {

using testing::ShapeSample;

// Sensor positions on a sphere of radius `distance` around the shape (6 axis + 8 diagonal).
std::vector<Eigen::Vector3f> sensorsAround(const Eigen::Vector3f& centre, float distance) {
  std::vector<Eigen::Vector3f> sensors;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x != 0 || y != 0 || z != 0) sensors.push_back(centre + distance * Eigen::Vector3f(x, y, z).normalized());
  return sensors;
}

// Feeds a sample as scans: each point is "seen" by the sensor most aligned with its normal.
void feedAsScans(SemanticMesher& mesher, std::uint32_t id, const ShapeSample& sample,
                 const std::vector<Eigen::Vector3f>& sensors) {
  std::vector<std::vector<Eigen::Vector3f>> scans(sensors.size());
  for (std::size_t i = 0; i < sample.points.size(); ++i) {
    std::size_t best = 0;
    float best_dot = -2.0f;
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      const float dot = sample.normals[i].dot((sensors[s] - sample.points[i]).normalized());
      if (dot > best_dot) {
        best_dot = dot;
        best = s;
      }
    }
    scans[best].push_back(sample.points[i]);
  }
  for (std::size_t s = 0; s < sensors.size(); ++s) {
    if (!scans[s].empty()) mesher.addPoints(id, scans[s], sensors[s]);
  }
}

MesherParams defaultParams() {
  MesherParams params;
  params.meshing.leaf_m = 0.1f;
  return params;
}

// Closed shape, fully observed: closed mesh, vertices near the surface, normals outward.
void expectClosedAccurateOutward(const ShapeSample& sample, const char* name, float leaf) {
  MesherParams params = defaultParams();
  params.meshing.leaf_m = leaf;
  SemanticMesher mesher(params);
  feedAsScans(mesher, 1, sample, sensorsAround(sample.centre, 6.0f));
  const RemeshReport report = mesher.remesh(1);
  ASSERT_EQ(report.status, ReconstructionStatus::kOk) << name << ": " << report.diagnostic;
  const auto snap = mesher.snapshot(1);
  ASSERT_TRUE(snap.has_value());
  const Mesh& mesh = snap->mesh;
  ASSERT_GT(mesh.faces.size(), 100u) << name;
  ::testing::Test::RecordProperty(std::string(name) + "_leaf_" + std::to_string(leaf) + "_boundary_edges",
                 static_cast<int>(snap->boundary.boundary_edges.size()));
  EXPECT_TRUE(snap->boundary.closed()) << name << ": " << snap->boundary.holes.size() << " holes, largest perimeter "
                                       << (snap->boundary.holes.empty() ? 0.0 : snap->boundary.holes[0].perimeter_m);
  for (const Eigen::Vector3f& v : mesh.vertices) {
    ASSERT_LE(std::abs(sample.signed_distance(v)), leaf) << name << ": vertex off the surface";
  }
  // Outward: moving from the centroid along the normal increases the signed distance.
  std::size_t outward = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3f c = mesh.faceCentroid(f);
    const float step = 0.02f;
    if (sample.signed_distance(c + step * mesh.face_normals[f]) > sample.signed_distance(c - step * mesh.face_normals[f])) {
      ++outward;
    }
  }
  EXPECT_GE(static_cast<double>(outward), 0.99 * mesh.faces.size()) << name << ": outward " << outward << " of "
                                                                     << mesh.faces.size();
}

TEST(Reconstruction, SphereIsClosedAccurateAndOutward) {
  const auto sample = testing::sampleSphere({1, 2, 3}, 1.0f, 8000, 0.005f, 1);
  expectClosedAccurateOutward(sample, "sphere", 0.1f);
  expectClosedAccurateOutward(sample, "sphere", 0.2f);
}

TEST(Reconstruction, BoxIsClosedAccurateAndOutward) {
  const auto sample = testing::sampleBox({0, 0, 1}, {1.0f, 0.75f, 0.5f}, 12000, 0.005f, 2);
  expectClosedAccurateOutward(sample, "box", 0.1f);
  expectClosedAccurateOutward(sample, "box", 0.2f);
}

TEST(Reconstruction, CappedCylinderIsClosedAccurateAndOutward) {
  const auto sample = testing::sampleCylinder({-2, 0, 0}, 0.8f, 2.0f, 12000, 0.005f, 3);
  expectClosedAccurateOutward(sample, "cylinder", 0.1f);
  expectClosedAccurateOutward(sample, "cylinder", 0.2f);
}

TEST(Reconstruction, MissingSideGivesHoleOnThatSide) {
  const ShapeSample full = testing::sampleSphere({0, 0, 0}, 1.0f, 8000, 0.005f, 4);
  const ShapeSample cut = testing::filterSamples(full, [](const Eigen::Vector3f& p) { return p.x() < 0.6f; });
  SemanticMesher mesher(defaultParams());
  feedAsScans(mesher, 7, cut, sensorsAround(cut.centre, 6.0f));
  ASSERT_EQ(mesher.remesh(7).status, ReconstructionStatus::kOk);
  const auto snap = mesher.snapshot(7);
  ASSERT_FALSE(snap->boundary.holes.empty());
  const Hole& hole = snap->boundary.holes.front();  // largest first
  EXPECT_GT(hole.centroid.x(), 0.45f);
  EXPECT_LT(std::abs(hole.centroid.y()), 0.2f);
  EXPECT_LT(std::abs(hole.centroid.z()), 0.2f);
  const double rim = 2.0 * M_PI * std::sqrt(1.0 - 0.36);  // circle x = 0.6 on the unit sphere
  EXPECT_NEAR(hole.perimeter_m, rim, 0.35 * rim);
  EXPECT_TRUE(hole.closed_loop);
  EXPECT_FALSE(hole.faces.empty());
}

TEST(Reconstruction, NormalsPointTowardTheObservingSide) {
  // Seen from inside (sensor at the centre, like a room): normals must point inward.
  const ShapeSample sphere = testing::sampleSphere({0, 0, 0}, 2.0f, 12000, 0.005f, 5);
  SemanticMesher mesher(defaultParams());
  mesher.addPoints(1, sphere.points, Eigen::Vector3f::Zero());
  ASSERT_EQ(mesher.remesh(1).status, ReconstructionStatus::kOk);
  const Mesh mesh = mesher.snapshot(1)->mesh;
  std::size_t inward = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) inward += mesh.face_normals[f].dot(mesh.faceCentroid(f)) < 0.0f;
  EXPECT_GE(static_cast<double>(inward), 0.99 * mesh.faces.size());
}

TEST(Reconstruction, OpenSurfaceWithoutViewsIsOrientedAwayFromItsCentroid) {
  // Half sphere, no sensor information (offline mode): geometric fallback.
  const ShapeSample half = testing::filterSamples(testing::sampleSphere({0, 0, 0}, 1.0f, 6000, 0.003f, 6),
                                                  [](const Eigen::Vector3f& p) { return p.z() > 0.0f; });
  OrientedCloud cloud;
  cloud.points = half.points;
  const MeshBuild build = buildMesh(cloud, MeshingParams{});
  ASSERT_EQ(build.status, ReconstructionStatus::kOk) << build.diagnostic;
  EXPECT_GE(build.orientation.oriented_by_geometry, 1u);
  std::size_t outward = 0;
  for (std::size_t f = 0; f < build.mesh.faces.size(); ++f) {
    outward += build.mesh.face_normals[f].dot(build.mesh.faceCentroid(f)) > 0.0f;
  }
  EXPECT_GE(static_cast<double>(outward), 0.99 * build.mesh.faces.size());
  EXPECT_FALSE(build.boundary.closed());  // the equator is a hole
}

TEST(Reconstruction, DegenerateCloudsGiveDiagnostics) {
  const AfsrParams params;
  std::vector<Eigen::Vector3f> few(5, Eigen::Vector3f::Zero());
  for (int i = 0; i < 5; ++i) few[i] = Eigen::Vector3f(i, i * i, i * i * i);
  EXPECT_EQ(reconstructSurface(few, params).status, ReconstructionStatus::kTooFewPoints);

  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 100; ++i) line.emplace_back(0.1f * i, 0.2f * i, -0.05f * i);
  EXPECT_EQ(reconstructSurface(line, params).status, ReconstructionStatus::kCollinear);

  std::vector<Eigen::Vector3f> plane;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) plane.emplace_back(0.1f * i, 0.1f * j, 2.0f);
  const ReconstructionResult coplanar = reconstructSurface(plane, params);
  EXPECT_EQ(coplanar.status, ReconstructionStatus::kCoplanar);
  EXPECT_FALSE(coplanar.diagnostic.empty());

  std::vector<Eigen::Vector3f> same(200, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(reconstructSurface(same, params).status, ReconstructionStatus::kTooFewPoints);

  std::vector<Eigen::Vector3f> bad = testing::sampleSphere({0, 0, 0}, 1, 100, 0, 1).points;
  bad[10].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(reconstructSurface(bad, params).status, ReconstructionStatus::kNonFinite);

  // Through the mesher: no mesh, a status, no crash.
  SemanticMesher mesher(defaultParams());
  mesher.addPoints(3, plane, Eigen::Vector3f(0, 0, 10));
  const RemeshReport report = mesher.remesh(3);
  EXPECT_EQ(report.status, ReconstructionStatus::kCoplanar);
  EXPECT_FALSE(report.mesh_replaced);
  EXPECT_TRUE(mesher.snapshot(3)->mesh.empty());
  EXPECT_EQ(mesher.remesh(99).status, ReconstructionStatus::kTooFewPoints);  // unknown semantic
}

TEST(Reconstruction, NoisyPlaneStillMeshes) {
  std::mt19937 rng(9);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::uniform_real_distribution<float> unit(0.0f, 2.0f);
  std::vector<Eigen::Vector3f> plane;
  for (int i = 0; i < 4000; ++i) plane.emplace_back(unit(rng), unit(rng), noise(rng));
  SemanticMesher mesher(defaultParams());
  mesher.addPoints(1, plane, Eigen::Vector3f(1, 1, 5));
  ASSERT_EQ(mesher.remesh(1).status, ReconstructionStatus::kOk);
  const auto snap = mesher.snapshot(1);
  // Toward the sensor above; AFSR may leave a few near-vertical slivers in 1 cm noise.
  std::size_t up = 0;
  for (const auto& n : snap->mesh.face_normals) up += n.z() > 0.9f;  // within ~25 deg
  EXPECT_GE(static_cast<double>(up), 0.95 * snap->mesh.faces.size()) << up << " of " << snap->mesh.faces.size();
  EXPECT_NEAR(snap->mesh.surfaceArea(), 4.0, 0.6);
}

// A stereo camera's far returns: 8 cm noise spreads a plane over several 0.2 m voxel layers.
TEST(Reconstruction, JetSmoothingThinsANoisyShellAndKeepsACleanShape) {
  std::mt19937 rng(4);
  std::normal_distribution<float> noise(0.0f, 0.08f);
  std::uniform_real_distribution<float> unit(0.0f, 4.0f);
  std::vector<Eigen::Vector3f> plane;
  for (int i = 0; i < 40000; ++i) plane.emplace_back(unit(rng), unit(rng), noise(rng));
  auto rmsOffPlane = [](const Mesh& m) {
    double sum = 0;
    for (const auto& v : m.vertices) sum += double(v.z()) * v.z();
    return std::sqrt(sum / double(m.vertices.size()));
  };
  double rms[2] = {0, 0};
  for (int smooth : {0, 1}) {
    MesherParams params;
    params.meshing.leaf_m = 0.2f;
    params.meshing.smoothing_neighbours = smooth ? 24 : 0;
    SemanticMesher mesher(params);
    mesher.addPoints(1, plane, Eigen::Vector3f(2, 2, 5));
    ASSERT_EQ(mesher.remesh(1).status, ReconstructionStatus::kOk);
    rms[smooth] = rmsOffPlane(mesher.snapshot(1)->mesh);
  }
  EXPECT_LT(rms[1], 0.5 * rms[0]) << "rms off the plane " << rms[0] << " m unsmoothed, " << rms[1] << " m smoothed";
  // A clean sphere's points stay on it (a quadric fits a sphere locally), and too few points to
  // fit stay where they are.
  const auto sphere = testing::sampleSphere({0, 0, 0}, 1.0f, 2000, 0.0f, 3);
  for (const auto& p : jetSmooth(sphere.points, 24)) EXPECT_NEAR(p.norm(), 1.0f, 0.01f);
  const std::vector<Eigen::Vector3f> few(sphere.points.begin(), sphere.points.begin() + 10);
  EXPECT_EQ(jetSmooth(few, 24), few);
}

TEST(Subsampler, SplitsExtentsThatOverflowPclVoxelIndex) {
  OrientedCloud cloud;
  const Eigen::Vector3f corners[4] = {{-1500, -1500, -1500}, {1500, 1500, 1500}, {1500, -1500, 0}, {0, 0, 0}};
  for (const auto& c : corners)
    for (int i = 0; i < 50; ++i) cloud.points.push_back(c + Eigen::Vector3f(0.001f, 0.002f, 0.003f) * (i % 3));
  ASSERT_GT(voxelIndexCount({-1500, -1500, -1500}, {1500, 1500, 1500}, 0.01f), 2147483647.0);
  VoxelFilterStats stats;
  const OrientedCloud out = voxelDownsample(cloud, 0.01f, &stats);
  EXPECT_GT(stats.chunks, 1u);
  EXPECT_EQ(out.size(), 4u);  // one voxel per cluster: PCL alone would have returned all 200 points
}

TEST(Subsampler, AveragesViewDirectionsAndRejectsBadInput) {
  OrientedCloud cloud;
  cloud.points = {{0.01f, 0.01f, 0.01f}, {0.02f, 0.02f, 0.02f}, {std::nanf(""), 0, 0}};
  cloud.view_dirs = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  VoxelFilterStats stats;
  const OrientedCloud out = voxelDownsample(cloud, 0.1f, &stats);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(stats.dropped_points, 1u);
  EXPECT_NEAR(out.view_dirs[0].x(), std::sqrt(0.5f), 1e-4f);
  EXPECT_NEAR(out.view_dirs[0].norm(), 1.0f, 1e-5f);
  EXPECT_THROW(voxelDownsample(cloud, 0.0f), std::invalid_argument);
  cloud.view_dirs.pop_back();
  EXPECT_THROW(voxelDownsample(cloud, 0.1f), std::invalid_argument);
}

TEST(Accumulation, RejectsNonFiniteAndOutOfBoundsWithCounts) {
  MesherParams params = defaultParams();
  params.bounds = Eigen::AlignedBox3f(Eigen::Vector3f(-10, -10, -10), Eigen::Vector3f(10, 10, 10));
  params.max_point_range_m = 50.0f;
  SemanticMesher mesher(params);
  const float inf = std::numeric_limits<float>::infinity();
  const AddResult r = mesher.addPoints(
      4, {{0, 0, 0}, {std::nanf(""), 0, 0}, {inf, 0, 0}, {20, 0, 0}, {1, 1, 1}, {9, 9, 9}}, Eigen::Vector3f(0, 0, -45));
  EXPECT_EQ(r.accepted, 2u);
  EXPECT_EQ(r.rejected_non_finite, 2u);
  EXPECT_EQ(r.rejected_out_of_bounds, 1u);
  EXPECT_EQ(r.rejected_out_of_range, 1u);  // (9,9,9) is 55.5 m from the sensor
  const AddResult bad_origin = mesher.addPoints(4, {{0, 0, 0}}, Eigen::Vector3f(std::nanf(""), 0, 0));
  EXPECT_EQ(bad_origin.accepted, 0u);
  EXPECT_EQ(bad_origin.rejected_non_finite, 1u);
  const auto stats = mesher.cloudStats(4);
  EXPECT_EQ(stats->stored_points, 2u);
  EXPECT_EQ(stats->rejected_non_finite, 3u);
  EXPECT_TRUE(stats->bounds.contains(Eigen::Vector3f(0.5f, 0.5f, 0.5f)));
  MesherParams bad = defaultParams();
  bad.meshing.leaf_m = -1.0f;
  EXPECT_THROW(SemanticMesher{bad}, std::invalid_argument);
  bad = defaultParams();
  bad.coverage.theta_i_max_rad = 0.0f;
  EXPECT_THROW(SemanticMesher{bad}, std::invalid_argument);

  // Running-box crop: a far, mislabelled return does not stretch the semantic.
  MesherParams cropped = defaultParams();
  cropped.max_semantic_extent_m = 30.0f;
  SemanticMesher crop_mesher(cropped);
  const AddResult c = crop_mesher.addPoints(1, {{0, 0, 0}, {5, 5, 5}, {400, 0, 0}, {-20, 0, 0}}, Eigen::Vector3f(0, 0, 10));
  EXPECT_EQ(c.accepted, 3u);
  EXPECT_EQ(c.rejected_out_of_bounds, 1u);
  EXPECT_LE(crop_mesher.cloudStats(1)->bounds.sizes().maxCoeff(), 30.0f);
}

TEST(Accumulation, StoreStaysBoundedAndStillMeshes) {
  MesherParams params = defaultParams();
  params.max_points_per_semantic = 20000;
  SemanticMesher mesher(params);
  for (unsigned scan = 0; scan < 20; ++scan) {
    const ShapeSample s = testing::sampleSphere({0, 0, 0}, 1.5f, 5000, 0.005f, 100 + scan);
    feedAsScans(mesher, 2, s, sensorsAround(s.centre, 6.0f));
    ASSERT_LE(mesher.cloudStats(2)->stored_points, params.max_points_per_semantic);
  }
  const auto stats = mesher.cloudStats(2);
  EXPECT_GT(stats->compactions, 0u);
  EXPECT_EQ(stats->accepted_total, 100000u);
  ASSERT_EQ(mesher.remesh(2).status, ReconstructionStatus::kOk);
  EXPECT_TRUE(mesher.snapshot(2)->boundary.closed());
}

TEST(Accumulation, ConcurrentIngestionAndRemeshAreSafe) {
  SemanticMesher mesher(defaultParams());
  const ShapeSample s = testing::sampleSphere({0, 0, 0}, 1.0f, 200, 0.005f, 11);
  std::atomic<bool> done{false};
  std::thread worker([&] {
    while (!done.load()) {
      for (std::uint32_t id : mesher.dirtySemantics()) mesher.remesh(id);
      mesher.markCameraViewAll(CameraView::fromYawPitch({4, 0, 0}, static_cast<float>(M_PI), 0, 2.0f, 1.5f, 10.0f));
    }
  });
  std::size_t added = 0;
  for (int batch = 0; batch < 60; ++batch) {
    const ShapeSample b = testing::sampleSphere({0, 0, 0}, 1.0f, 200, 0.005f, 1000 + batch);
    added += mesher.addPoints(static_cast<std::uint32_t>(batch % 3), b.points, Eigen::Vector3f(0, 0, 5)).accepted;
  }
  done = true;
  worker.join();
  std::uint64_t total = 0;
  for (std::uint32_t id : mesher.semanticIds()) {
    total += mesher.cloudStats(id)->accepted_total;
    EXPECT_EQ(mesher.remesh(id).status, ReconstructionStatus::kOk);
    const auto dirty = mesher.dirtySemantics();
    EXPECT_EQ(std::count(dirty.begin(), dirty.end(), id), 0);
  }
  EXPECT_EQ(total, added);
}

TEST(Reconstruction, RandomDegenerateInputsNeverCrash) {
  // Near-degenerate, tiny, clustered and far-from-origin clouds: a status, never a crash.
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> count(0, 60);
  std::size_t ok = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int kind = trial % 6;
    const float eps = std::pow(10.0f, -static_cast<float>(trial % 7));
    const Eigen::Vector3f offset = (kind == 5) ? Eigen::Vector3f(1e5f, -2e5f, 3e4f) : Eigen::Vector3f::Zero();
    OrientedCloud cloud;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3f p(unit(rng), unit(rng), unit(rng));
      if (kind == 0) p.z() *= eps;                         // nearly flat
      if (kind == 1) p.y() *= eps, p.z() *= eps;           // nearly a line
      if (kind == 2) p = Eigen::Vector3f(i % 3, 0, 0) + eps * p;  // three tight clusters
      if (kind == 3) p *= 3.0f;                            // sparse blob
      if (kind == 4 && i % 2 == 0 && i > 0) p = cloud.points.back();  // duplicates
      cloud.points.push_back(offset + p);
    }
    MeshingParams params;
    params.leaf_m = 0.05f;
    const MeshBuild build = buildMesh(cloud, params);
    if (build.status == ReconstructionStatus::kOk) {
      ++ok;
      ASSERT_EQ(build.mesh.face_normals.size(), build.mesh.faces.size());
      for (const Face& f : build.mesh.faces)
        for (std::uint32_t v : f) ASSERT_LT(v, build.mesh.vertices.size());
    } else {
      ASSERT_FALSE(build.diagnostic.empty()) << toString(build.status);
      ASSERT_TRUE(build.mesh.empty());
    }
  }
  EXPECT_GT(ok, 0u);
}

TEST(Topology, BoundaryOfASquareIsOneClosedLoop) {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.faces = {{0, 1, 2}, {0, 3, 2}};  // second face wound inconsistently on purpose
  const OrientationStats o = orientFaces(mesh, {});
  EXPECT_EQ(o.components, 1u);
  EXPECT_NEAR(mesh.face_normals[0].dot(mesh.face_normals[1]), 1.0f, 1e-6f);
  const BoundaryAnalysis b = analyseBoundary(mesh, HoleParams{0.0, 3});
  EXPECT_EQ(b.boundary_edges.size(), 4u);
  ASSERT_EQ(b.holes.size(), 1u);
  EXPECT_NEAR(b.holes[0].perimeter_m, 4.0, 1e-6);
  EXPECT_TRUE(b.holes[0].closed_loop);
  EXPECT_TRUE(b.holes[0].centroid.isApprox(Eigen::Vector3f(0.5f, 0.5f, 0.0f), 1e-5f));
  EXPECT_EQ(b.holes[0].faces.size(), 2u);
  const BoundaryAnalysis ignored = analyseBoundary(mesh, HoleParams{5.0, 3});
  EXPECT_TRUE(ignored.closed());
  EXPECT_EQ(ignored.ignored_gaps, 1u);
  EXPECT_EQ(ignored.boundary_edges.size(), 4u);
}

TEST(Topology, TetrahedronIsClosedAndOrientedOutward) {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.faces = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};  // mixed winding
  orientFaces(mesh, {});
  const Eigen::Vector3f centre(0.25f, 0.25f, 0.25f);
  for (std::size_t f = 0; f < 4; ++f) EXPECT_GT(mesh.face_normals[f].dot(mesh.faceCentroid(f) - centre), 0.0f);
  EXPECT_TRUE(analyseBoundary(mesh, HoleParams{}).boundary_edges.empty());
}

TEST(MesherParams, AnErrorNamesTheMeshingConfigKey) {
  MesherParams params;
  params.coverage.theta_i_max_rad = 2.0f;  // read from coverage.theta_i_max_deg
  try {
    validate(params);
    FAIL() << "expected core::ParamError";
  } catch (const core::ParamError& e) {
    EXPECT_EQ(e.key(), "coverage.theta_i_max_deg");
    EXPECT_EQ(e.problem(), "must be in [1, 90] (got 114.592)");
  }
  params = MesherParams{};
  params.coverage.theta_i_max_rad = static_cast<float>(core::degToRad(90));  // as the node reads 90
  EXPECT_NO_THROW(validate(params));
  params.meshing.leaf_m = 0.005f;
  try {
    validate(params);
    FAIL() << "expected core::ParamError";
  } catch (const core::ParamError& e) {
    EXPECT_EQ(e.key(), "leaf");
    EXPECT_EQ(e.problem(), "must be in [0.01, 2] (got 0.005)");
  }
  EXPECT_NO_THROW(validate(params.meshing));  // the offline mode meshes at finer leaves
}

}  // namespace
}  // namespace swap::meshing
