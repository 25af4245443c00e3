#include "io/mesh_file.hpp"

#include "core/temp_dir.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace swap::io {
namespace {

namespace fs = std::filesystem;

double area(const TriangleMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return a;
}

// Positive for a closed mesh whose triangles wind counter-clockwise seen from outside.
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

using core::TempDir;

// Writes `contents` to `name` in `dir`; returns its path.
std::string write(const TempDir& dir, const std::string& name, const std::string& contents) {
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

// Unit cube [0,1]^3 as 6 quads, counter-clockwise from outside.
const char* kCubeVertices =
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n";
const char* kCubeQuads[] = {"0 3 2 1", "4 5 6 7", "0 1 5 4", "2 3 7 6", "0 4 7 3", "1 2 6 5"};

TEST(MeshFile, OffCubeWithCommentsAndColours) {
  TempDir dir;
  std::string off = "OFF\n# a comment\n8 6 0\n";
  off += kCubeVertices;
  for (const char* q : kCubeQuads) off += std::string("4 ") + q + " 255 0 0\n";  // trailing face colour
  const TriangleMesh m = readMeshFile(write(dir, "cube.off", off));
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(area(m), 6.0, 1e-12);
  EXPECT_NEAR(signedVolume(m), 1.0, 1e-12);  // outward orientation kept
}

TEST(MeshFile, ObjSlashFormsAndNegativeIndices) {
  TempDir dir;
  const std::string obj =
      "# triangle and a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\n"
      "f 1/1/1 2/1/1 3/1/1\nf -4//1 -2//1 -1//1\no quad\nf 1 2 3 4\n";
  const TriangleMesh m = readMeshFile(write(dir, "a.OBJ", obj));
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.triangles[1], (std::array<uint32_t, 3>{0, 2, 3}));
  EXPECT_NEAR(area(m), 0.5 + 0.5 + 1.0, 1e-12);
}

TEST(MeshFile, PlyAscii) {
  TempDir dir;
  std::string ply =
      "ply\nformat ascii 1.0\ncomment cube\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  std::istringstream vs(kCubeVertices);
  std::string line;
  while (std::getline(vs, line)) ply += line + " 7\n";
  for (const char* q : kCubeQuads) ply += std::string("4 ") + q + "\n";
  const TriangleMesh m = readMeshFile(write(dir, "cube.ply", ply));
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(m), 1.0, 1e-6);
}

template <typename T>
void put(std::string& out, T v, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

std::string binaryTrianglePly(bool big_endian) {
  std::string ply = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                    "property float confidence\nelement face 1\nproperty list uchar uint vertex_index\n"
                    "property int flags\nend_header\n";
  const double v[3][3] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  for (const auto& p : v) {
    for (double c : p) put(ply, c, big_endian);
    put(ply, 0.5f, big_endian);
  }
  put(ply, static_cast<uint8_t>(3), big_endian);
  for (uint32_t i : {0u, 1u, 2u}) put(ply, i, big_endian);
  put(ply, static_cast<int32_t>(-1), big_endian);
  return ply;
}

TEST(MeshFile, PlyBinaryBothEndiannesses) {
  TempDir dir;
  for (bool be : {false, true}) {
    const TriangleMesh m = readMeshFile(write(dir, be ? "be.ply" : "le.ply", binaryTrianglePly(be)));
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_NEAR(area(m), 2.0, 1e-12);
    EXPECT_DOUBLE_EQ(m.vertices[1].x(), 2.0);
  }
}

TEST(MeshFile, ErrorsNameTheFileAndProblem) {
  TempDir dir;
  auto expectError = [](const std::string& path, const std::string& fragment) {
    try {
      readMeshFile(path);
      FAIL() << "no error for " << path;
    } catch (const MeshFileError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expectError(write(dir, "bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "out of range");
  expectError(write(dir, "short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n"), "ends before");
  expectError(write(dir, "nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "not finite");
  expectError(write(dir, "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "index 0");
  std::string truncated = binaryTrianglePly(false);
  truncated.resize(truncated.size() - 6);
  expectError(write(dir, "trunc.ply", truncated), "truncated");
  expectError(write(dir, "noheader.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"), "end_header");
  expectError(write(dir, "x.stl", "solid"), "unsupported mesh extension");
  expectError(write(dir, "huge.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000000000\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\n0 0 0\n"),
              "count exceeds the file size");
  expectError((fs::temp_directory_path() / "swap_io_does_not_exist.obj").string(), "cannot open");
}

// Found by tests/fuzz: an element of 8.9e18 rows without properties kept the parser busy forever.
TEST(MeshFile, PlyElementsWithoutPropertiesAreSkippedAtOnce) {
  TempDir dir;
  const TriangleMesh m = readMeshFile(write(dir, 
      "empty_rows.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nelement junk 8888888888888888888\nelement face 1\n"
                        "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(m.triangles.size(), 1u);
}

}  // namespace
}  // namespace swap::io
