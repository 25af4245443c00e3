#include "meshing/offline.hpp"
#include "meshing/ply_io.hpp"
#include "meshing/semantic_mesher.hpp"

#include "meshing/test_shapes.hpp"

#include "core/temp_dir.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace swap::meshing {
namespace {

namespace fs = std::filesystem;

using core::TempDir;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Mesh tetrahedron() {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1.5f, 0, 0}, {0, 1.25f, 0}, {0, 0, 0.123456789f}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  computeFaceNormals(mesh);
  return mesh;
}

void expectRoundTrip(PlyEncoding encoding, const std::string& path) {
  const Mesh mesh = tetrahedron();
  FaceCoverage coverage;
  coverage.reset(mesh.faces.size());
  coverage.inspected[1] = 1;
  coverage.best_distance_m[1] = 2.5f;
  coverage.inspected[3] = 1;
  coverage.best_distance_m[3] = 0.25f;
  writeMeshPly(path, mesh, &coverage, 7.0f, encoding);

  const PlyMesh back = readMeshPly(path);
  ASSERT_EQ(back.mesh.vertices.size(), mesh.vertices.size());
  ASSERT_EQ(back.mesh.faces, mesh.faces);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) EXPECT_EQ(back.mesh.vertices[v], mesh.vertices[v]);
  ASSERT_EQ(back.face_colours.size(), 4u);
  EXPECT_EQ(back.face_colours[0], kUninspectedColour);
  EXPECT_EQ(back.face_colours[1], distanceColour(2.5f, 7.0f));
  EXPECT_EQ(back.face_colours[3], distanceColour(0.25f, 7.0f));
  ASSERT_EQ(back.coverage.size(), 4u);
  EXPECT_EQ(back.coverage.inspected, coverage.inspected);
  EXPECT_FLOAT_EQ(back.coverage.best_distance_m[1], 2.5f);
  EXPECT_FALSE(std::isfinite(back.coverage.best_distance_m[0]));
}

TEST(PlyIo, BinaryRoundTrip) {
  TempDir dir;
  expectRoundTrip(PlyEncoding::kBinaryLittleEndian, dir.file("mesh.ply"));
  const std::string text = slurp(dir.file("mesh.ply"));
  EXPECT_NE(text.find("element face 4\nproperty list uchar int vertex_indices\nproperty uchar red"), std::string::npos);
}

TEST(PlyIo, AsciiRoundTrip) {
  TempDir dir;
  expectRoundTrip(PlyEncoding::kAscii, dir.file("mesh.ply"));
}

TEST(PlyIo, OrientedCloudRoundTripRestoresAMesher) {
  TempDir dir;
  MesherParams params;
  SemanticMesher mesher(params);
  const auto sphere = testing::sampleSphere({0, 0, 0}, 1.0f, 3000, 0.003f, 8);
  mesher.addPoints(4, sphere.points, Eigen::Vector3f(0, 0, 5));
  const OrientedCloud saved = mesher.cloud(4);
  writeCloudPly(dir.file("cloud.ply"), saved);
  const OrientedCloud loaded = readCloudPly(dir.file("cloud.ply"));
  ASSERT_EQ(loaded.size(), saved.size());
  EXPECT_EQ(loaded.points[17], saved.points[17]);
  EXPECT_EQ(loaded.view_dirs[17], saved.view_dirs[17]);
  SemanticMesher restored(params);
  EXPECT_EQ(restored.addOrientedPoints(4, loaded).accepted, saved.size());
  EXPECT_EQ(restored.cloud(4).view_dirs[5], saved.view_dirs[5]);
}

TEST(PlyIo, ColourMapEndsAndGrey) {
  EXPECT_EQ(distanceColour(0.0f, 7.0f), (Rgb{0, 0, 128}));     // near: dark blue
  EXPECT_EQ(distanceColour(7.0f, 7.0f), (Rgb{128, 0, 0}));     // at l_max: dark red
  EXPECT_EQ(distanceColour(70.0f, 7.0f), (Rgb{128, 0, 0}));    // clamped
  EXPECT_EQ(distanceColour(3.5f, 7.0f).g, 255);                // middle: green
  EXPECT_EQ(distanceColour(std::numeric_limits<float>::infinity(), 7.0f), kUninspectedColour);
}

void writeLabelledPly(const std::string& path, const std::vector<std::pair<std::vector<Eigen::Vector3f>, int>>& parts) {
  std::size_t total = 0;
  for (const auto& part : parts) total += part.first.size();
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex " << total
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uint label\nend_header\n";
  for (const auto& [points, label] : parts)
    for (const auto& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << label << '\n';
}

TEST(Offline, ReconstructsOneLabelAndWritesMeshAndHoleReport) {
  TempDir dir;
  const auto sphere = testing::sampleSphere({0, 0, 0}, 1.0f, 6000, 0.004f, 3);
  const auto cut = testing::filterSamples(sphere, [](const Eigen::Vector3f& p) { return p.z() < 0.5f; });
  const auto box = testing::sampleBox({5, 0, 0}, {0.5f, 0.5f, 0.5f}, 4000, 0.004f, 4);
  writeLabelledPly(dir.file("scene.ply"), {{cut.points, 3}, {box.points, 5}});

  const OfflineOptions options =
      parseOfflineArgs({"--cloud", dir.file("scene.ply"), "--label", "3", "--out", dir.file("s3.ply"), "--leaf", "0.1"});
  EXPECT_EQ(options.reportPath(), dir.file("s3.holes.json"));
  std::ostringstream log;
  ASSERT_EQ(runOffline(options, log), kExitOk) << log.str();
  const PlyMesh mesh = readMeshPly(dir.file("s3.ply"));
  ASSERT_GT(mesh.mesh.faces.size(), 100u);
  for (const auto& v : mesh.mesh.vertices) ASSERT_LT(v.norm(), 1.2f);  // only the sphere (label 3)
  const std::string report = slurp(dir.file("s3.holes.json"));
  EXPECT_NE(report.find("\"status\": \"ok\""), std::string::npos);
  EXPECT_NE(report.find("\"perimeter_m\""), std::string::npos);  // the cut at z = 0.5 is a hole
  EXPECT_NE(report.find("\"closed\": false"), std::string::npos);
  EXPECT_NE(report.find("\"faces\": " + std::to_string(mesh.mesh.faces.size())), std::string::npos);
}

TEST(Offline, DegenerateCloudWritesReportAndExitsOne) {
  TempDir dir;
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 50; ++i) line.emplace_back(0.1f * i, 0, 0);
  writeLabelledPly(dir.file("line.ply"), {{line, 1}});
  std::ostringstream log;
  EXPECT_EQ(runOffline(parseOfflineArgs({"--cloud", dir.file("line.ply"), "--out", dir.file("m.ply")}), log), kExitNoMesh);
  EXPECT_NE(slurp(dir.file("m.holes.json")).find("\"status\": \"collinear\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.file("m.ply")));
}

TEST(Offline, BadArgumentsAndInputsAreUsageErrors) {
  TempDir dir;
  EXPECT_THROW(parseOfflineArgs({"--cloud", "x.ply"}), UsageError);                       // no --out
  EXPECT_THROW(parseOfflineArgs({"--out", "m.ply"}), UsageError);                         // no --cloud
  EXPECT_THROW(parseOfflineArgs({"--cloud", "x.ply", "--out", "m.ply", "--leaf"}), UsageError);
  EXPECT_THROW(parseOfflineArgs({"--cloud", "x.ply", "--out", "m.ply", "--leaf", "abc"}), UsageError);
  EXPECT_THROW(parseOfflineArgs({"--cloud", "x.ply", "--out", "m.ply", "--leaf", "-1"}), UsageError);
  EXPECT_THROW(parseOfflineArgs({"--cloud", "x.ply", "--out", "m.ply", "--label", "1.5"}), UsageError);
  EXPECT_THROW(parseOfflineArgs({"--cloud", "x.ply", "--out", "m.ply", "--bogus"}), UsageError);
  std::ostringstream log;
  EXPECT_THROW(runOffline(parseOfflineArgs({"--cloud", dir.file("none.ply"), "--out", dir.file("m.ply")}), log),
               UsageError);
  std::ofstream(dir.file("nolabel.ply")) << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                            "property float y\nproperty float z\nend_header\n1 1 1\n";
  EXPECT_THROW(
      runOffline(parseOfflineArgs({"--cloud", dir.file("nolabel.ply"), "--label", "2", "--out", dir.file("m.ply")}), log),
      UsageError);
  EXPECT_TRUE(isOfflineInvocation({"--out", "a", "--cloud", "b"}));
  EXPECT_FALSE(isOfflineInvocation({"--dds"}));
}

TEST(Offline, AnXyzFileWithNormalsIsOrientedByThem) {
  // A closed sphere as CGAL writes points with normals (x y z nx ny nz): the file's normals orient
  // the faces, all outward; the same points without normals orient by geometry.
  TempDir dir;
  const auto sphere = testing::sampleSphere({0, 0, 0}, 1.0f, 6000, 0.002f, 5);
  {
    std::ofstream with(dir.file("n.xyz")), without(dir.file("p.xyz"));
    for (std::size_t i = 0; i < sphere.points.size(); ++i) {
      const auto& p = sphere.points[i];
      const auto& n = sphere.normals[i];
      with << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << n.x() << ' ' << n.y() << ' ' << n.z() << '\n';
      without << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
  }
  std::ostringstream log;
  ASSERT_EQ(runOffline(parseOfflineArgs({"--cloud", dir.file("n.xyz"), "--out", dir.file("n.ply"), "--leaf", "0.1"}), log),
            kExitOk)
      << log.str();
  EXPECT_NE(log.str().find("oriented by the file's normals"), std::string::npos) << log.str();
  const Mesh mesh = readMeshPly(dir.file("n.ply")).mesh;
  ASSERT_GT(mesh.faces.size(), 100u);
  std::size_t outward = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const Eigen::Vector3f a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    if ((b - a).cross(c - a).dot((a + b + c) / 3.0f) > 0) ++outward;
  }
  EXPECT_EQ(outward, mesh.faces.size());
  std::ostringstream plain;
  ASSERT_EQ(runOffline(parseOfflineArgs({"--cloud", dir.file("p.xyz"), "--out", dir.file("p.ply"), "--leaf", "0.1"}), plain),
            kExitOk);
  EXPECT_EQ(plain.str().find("oriented by the file's normals"), std::string::npos);
}

}  // namespace
}  // namespace swap::meshing
