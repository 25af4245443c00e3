#include "io/cloud_file.hpp"
#include "io/ply.hpp"

#include "core/temp_dir.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace swap::io {
namespace {

using core::TempDir;

// `read` must throw a std::runtime_error whose message contains `text`.
template <class Read>
void expectRuntimeError(Read read, const std::string& text) {
  try {
    read();
    FAIL() << "expected an exception containing '" << text << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(Ply, BadFilesThrowClearErrors) {
  TempDir dir;
  EXPECT_THROW(readPly(dir.file("missing.ply")), std::runtime_error);
  std::ofstream(dir.file("junk.ply")) << "not a ply\n";
  EXPECT_THROW(readPly(dir.file("junk.ply")), std::runtime_error);
  std::ofstream(dir.file("trunc.ply"), std::ios::binary)
      << "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nend_header\n1234";
  expectRuntimeError([&] { readPly(dir.file("trunc.ply")); }, "exceeds the file size");
  std::ofstream(dir.file("badtype.ply")) << "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n1\n";
  EXPECT_THROW(readPly(dir.file("badtype.ply")), std::runtime_error);
}

// Crafted headers (issue: a PLY element of 10^18 rows without properties looped forever, a PCD
// declaring 10^8 points allocated ~1.2 GB before failing) fail fast or read what is there.
TEST(Ply, CraftedCountsFailFastWithoutAllocating) {
  TempDir dir;
  std::ofstream(dir.file("empty_element.ply"))
      << "ply\nformat ascii 1.0\nelement junk 1000000000000000000\nelement vertex 1\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n1 2 3\n";
  const auto start = std::chrono::steady_clock::now();
  const PlyData data = readPly(dir.file("empty_element.ply"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  ASSERT_NE(data.element("vertex"), nullptr);
  EXPECT_EQ(data.element("vertex")->count, 1u);
  std::ofstream(dir.file("huge_ascii.ply"))
      << "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nend_header\n1\n";
  expectRuntimeError([&] { readPly(dir.file("huge_ascii.ply")); }, "exceeds the file size");
}

TEST(CloudFile, PcdDeclaringMorePointsThanItHoldsFailsBeforeAllocating) {
  TempDir dir;
  std::ofstream(dir.file("huge.pcd"), std::ios::binary)
      << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000000\n"
         "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100000000\nDATA binary\n"
      << std::string(12, '\0');
  expectRuntimeError([&] { readCloudFile(dir.file("huge.pcd")); }, "declares 100000000 points");
}

TEST(CloudFile, ReadsLabelledPlyAsciiAndBinary) {
  TempDir dir;
  std::ofstream(dir.file("a.ply")) << "ply\nformat ascii 1.0\ncomment test\nelement vertex 3\n"
                                      "property float x\nproperty float y\nproperty float z\nproperty int label\n"
                                      "end_header\n0 0 0 1\n1 2 3 2\nnan 0 0 2\n";
  const LabelledCloud a = readCloudFile(dir.file("a.ply"));
  ASSERT_EQ(a.points.size(), 3u);
  ASSERT_TRUE(a.hasLabels());
  EXPECT_EQ(a.labels[1], 2);
  std::size_t dropped = 0;
  const auto two = selectPoints(a, 2, &dropped);
  ASSERT_EQ(two.size(), 1u);
  EXPECT_EQ(dropped, 1u);
  EXPECT_EQ(two[0], Eigen::Vector3f(1, 2, 3));

  {  // big-endian binary with double coordinates and a uchar label
    std::ofstream out(dir.file("b.ply"), std::ios::binary);
    out << "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
           "property double z\nproperty uchar label\nend_header\n";
    auto putBigDouble = [&](double v) {
      unsigned char bytes[8];
      std::memcpy(bytes, &v, 8);
      for (int i = 7; i >= 0; --i) out.put(static_cast<char>(bytes[i]));
    };
    for (int i = 0; i < 2; ++i) {
      putBigDouble(0.5 + i);
      putBigDouble(-1.0);
      putBigDouble(2.0 * i);
      out.put(static_cast<char>(7 + i));
    }
  }
  const LabelledCloud b = readCloudFile(dir.file("b.ply"));
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_EQ(b.points[1], Eigen::Vector3f(1.5f, -1.0f, 2.0f));
  EXPECT_EQ(b.labels[1], 8);

  std::ofstream(dir.file("nolabel.ply")) << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                            "property float y\nproperty float z\nend_header\n1 1 1\n";
  const LabelledCloud c = readCloudFile(dir.file("nolabel.ply"));
  EXPECT_FALSE(c.hasLabels());
  EXPECT_EQ(selectPoints(c, std::nullopt).size(), 1u);
  EXPECT_THROW(selectPoints(c, 3), std::runtime_error);
  EXPECT_THROW(readCloudFile(dir.file("cloud.xyz")), std::runtime_error);
}

// Found by tests/fuzz (corpus/parsers/pcd_*): PCL's reader crashes (SEGV) on some files that are
// no PCD at all, and a mangled COUNT line gave it a blob of no points whose conversion took the
// address of element 0 of an empty vector. The header is now checked line by line first.
TEST(CloudFile, MalformedPcdHeadersAreRefusedBeforePclReadsThem) {
  TempDir dir;
  std::ofstream(dir.file("off.pcd")) << "=OFF2\n3 0 1 3\n3 0 2 3\n4 1 2 3 0\n";
  expectRuntimeError([&] { readCloudFile(dir.file("off.pcd")); }, "header line 1: '=OFF2' where FIELDS belongs");
  std::ofstream(dir.file("count.pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\n"
                                          "CO\xd5NT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n"
                                          "DATA ascii\n0 0 0 1\n1 2 3 4\n";
  expectRuntimeError([&] { readCloudFile(dir.file("count.pcd")); }, "header line 6");
  std::ofstream(dir.file("points.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n";
  expectRuntimeError([&] { readCloudFile(dir.file("points.pcd")); }, "POINTS is not WIDTH x HEIGHT");
  std::ofstream(dir.file("size.pcd")) << "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n";
  expectRuntimeError([&] { readCloudFile(dir.file("size.pcd")); }, "SIZE has 2 entries for 3 fields");
}

// Found by tests/fuzz (corpus/parsers/pcd_ascii_body_not_numbers): PCL's ASCII body reader
// crashed on a header line repeated as data. The body is now read strictly, line by point.
TEST(CloudFile, MalformedPcdAsciiBodiesAreRefusedNamingTheLine) {
  TempDir dir;
  const auto header = [](int points) {
    return "FIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\nPOINTS " +
           std::to_string(points) + "\nDATA ascii\n";
  };
  std::ofstream(dir.file("words.pcd")) << header(1) << "COUNT ( 1 1 1";
  expectRuntimeError([&] { readCloudFile(dir.file("words.pcd")); }, "data line 1: 'COUNT' is not a number");
  std::ofstream(dir.file("glued.pcd")) << header(2) << "1 2 3 4\n1 2 3x 4\n";
  expectRuntimeError([&] { readCloudFile(dir.file("glued.pcd")); }, "data line 2: '3x' is not a number");
  std::ofstream(dir.file("short.pcd")) << header(1) << "1 2 3         \n";
  expectRuntimeError([&] { readCloudFile(dir.file("short.pcd")); },
                     "data line 1: 3 values where the header's fields have 4");
  std::ofstream(dir.file("few.pcd")) << header(2) << "1 2 3 4\n\n\n\n\n\n\n\n\n\n\n";
  expectRuntimeError([&] { readCloudFile(dir.file("few.pcd")); }, "holds 1 points, fewer than its header's 2");
  std::ofstream(dir.file("huge.pcd")) << header(100000000) << "1 2 3 4\n";
  expectRuntimeError([&] { readCloudFile(dir.file("huge.pcd")); }, "declares 100000000 points");
  // A field of two values: x is its first.
  std::ofstream(dir.file("count.pcd")) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 2 1 1\nWIDTH 1\nHEIGHT 1\n"
                                          "POINTS 1\nDATA ascii\n\t5 6 7 nan\r\n";
  const LabelledCloud c = readCloudFile(dir.file("count.pcd"));
  ASSERT_EQ(c.points.size(), 1u);
  EXPECT_EQ(c.points[0].x(), 5.0f);
  EXPECT_EQ(c.points[0].y(), 7.0f);
  EXPECT_TRUE(std::isnan(c.points[0].z()));
}

// Binary data are still read by PCL, whose header reader would take data beginning "COUNT 2 1 1"
// for a COUNT line: refused when what it read is not the checked header.
TEST(CloudFile, PcdBinaryDataThatPclWouldReadAsHeaderAreRefused) {
  TempDir dir;
  const std::string header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  const float rest[3] = {1.0f, 2.0f, 3.0f};
  {
    std::ofstream out(dir.file("b.pcd"), std::ios::binary);
    out << header << "COUNT 2 1 1\n";  // 12 bytes: the first point's three floats
    out.write(reinterpret_cast<const char*>(rest), sizeof(rest));
  }
  expectRuntimeError([&] { readCloudFile(dir.file("b.pcd")); }, "PCL would read the start of its data as header lines");
  {
    std::ofstream out(dir.file("ok.pcd"), std::ios::binary);
    out << header;
    out.write(reinterpret_cast<const char*>(rest), sizeof(rest));
    out.write(reinterpret_cast<const char*>(rest), sizeof(rest));
  }
  const LabelledCloud ok = readCloudFile(dir.file("ok.pcd"));
  ASSERT_EQ(ok.points.size(), 2u);
  EXPECT_EQ(ok.points[1], Eigen::Vector3f(1, 2, 3));
}

TEST(CloudFile, ReadsPcdWithAndWithoutLabels) {
  TempDir dir;
  std::ofstream(dir.file("l.pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\n"
                                      "COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                                      "0 0 0 4\n1 1 1 5\n2 2 2 4\n";
  const LabelledCloud l = readCloudFile(dir.file("l.pcd"));
  ASSERT_EQ(l.points.size(), 3u);
  ASSERT_TRUE(l.hasLabels());
  EXPECT_EQ(selectPoints(l, 4).size(), 2u);
  std::ofstream(dir.file("n.pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                      "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                                      "0 0 0\n1 2 3\n";
  const LabelledCloud n = readCloudFile(dir.file("n.pcd"));
  EXPECT_FALSE(n.hasLabels());
  EXPECT_EQ(n.points[1], Eigen::Vector3f(1, 2, 3));
  EXPECT_THROW(readCloudFile(dir.file("absent.pcd")), std::runtime_error);
  // PCL's PointNormal fields, ascii and binary.
  const std::string header = "VERSION 0.7\nFIELDS x y z normal_x normal_y normal_z curvature\nSIZE 4 4 4 4 4 4 4\n"
                             "TYPE F F F F F F F\nCOUNT 1 1 1 1 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n";
  std::ofstream(dir.file("pn.pcd")) << header << "DATA ascii\n1 2 3 0 0 1 0.5\n";
  const LabelledCloud pn = readCloudFile(dir.file("pn.pcd"));
  ASSERT_TRUE(pn.hasNormals());
  EXPECT_EQ(pn.normals[0], Eigen::Vector3f(0, 0, 1));
  {
    std::ofstream out(dir.file("pb.pcd"), std::ios::binary);
    out << header << "DATA binary\n";
    const float record[7] = {1, 2, 3, 0, 1, 0, 0.5f};
    out.write(reinterpret_cast<const char*>(record), sizeof(record));
  }
  const LabelledCloud pb = readCloudFile(dir.file("pb.pcd"));
  ASSERT_TRUE(pb.hasNormals());
  EXPECT_EQ(pb.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(pb.normals[0], Eigen::Vector3f(0, 1, 0));
}

// Scanners and segmenters name the label field as they like; the caller says which.
TEST(CloudFile, TheLabelFieldIsNamedByTheCaller) {
  TempDir dir;
  std::ofstream(dir.file("s.ply")) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                      "property float z\nproperty int segment_index\nend_header\n0 0 0 3\n1 0 0 3\n0 1 0 4\n";
  EXPECT_FALSE(readCloudFile(dir.file("s.ply")).hasLabels());  // no field "label"
  const LabelledCloud ply = readCloudFile(dir.file("s.ply"), "segment_index");
  ASSERT_TRUE(ply.hasLabels());
  EXPECT_EQ(selectPoints(ply, 3).size(), 2u);
  {  // binary PCD with a ushort "class" field after an unused float
    std::ofstream out(dir.file("c.pcd"), std::ios::binary);
    out << "VERSION 0.7\nFIELDS x y z intensity class\nSIZE 4 4 4 4 2\nTYPE F F F F U\nCOUNT 1 1 1 1 1\nWIDTH 2\n"
           "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
    for (int i = 0; i < 2; ++i) {
      const float xyzi[4] = {1.0f * i, 2.0f, 3.0f, 0.5f};
      const std::uint16_t label = static_cast<std::uint16_t>(40000 + i);
      out.write(reinterpret_cast<const char*>(xyzi), sizeof(xyzi));
      out.write(reinterpret_cast<const char*>(&label), sizeof(label));
    }
  }
  const LabelledCloud pcd = readCloudFile(dir.file("c.pcd"), "class");
  ASSERT_EQ(pcd.points.size(), 2u);
  ASSERT_TRUE(pcd.hasLabels());
  EXPECT_EQ(pcd.points[1], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(pcd.labels[1], 40001);
}

TEST(CloudFile, ReadsXyzText) {
  TempDir dir;
  std::ofstream(dir.file("a.xyz")) << "# x y z label\n0 0 0 1\n1.5,2,3,2\n\n 4 5 6 2 # trailing comment\n";
  const LabelledCloud a = readCloudFile(dir.file("a.xyz"));
  ASSERT_EQ(a.points.size(), 3u);
  EXPECT_EQ(a.points[1], Eigen::Vector3f(1.5f, 2, 3));
  EXPECT_EQ(selectPoints(a, 2).size(), 2u);
  std::ofstream(dir.file("b.XYZ")) << "0 0 0\n1 1 1\n";
  EXPECT_FALSE(readCloudFile(dir.file("b.XYZ")).hasLabels());
  std::ofstream(dir.file("c.xyz")) << "0 0 0\n1 1 1 5\n";
  expectRuntimeError([&] { readCloudFile(dir.file("c.xyz")); }, "line 2: expected 3 columns");
  std::ofstream(dir.file("d.xyz")) << "0 0 zero\n";
  expectRuntimeError([&] { readCloudFile(dir.file("d.xyz")); }, "'zero' is not a number");
  std::ofstream(dir.file("e.stl")) << "solid\n";
  expectRuntimeError([&] { readCloudFile(dir.file("e.stl")); }, "unsupported cloud file");
}

TEST(CloudFile, ReadsXyzWithNormalsColoursAndNamedColumns) {
  TempDir dir;
  // Six columns of unit normals (as CGAL writes them): normals.
  std::ofstream(dir.file("n.xyz")) << "0 0 0 0 0 1\n1 0 0 0.6 0 -0.8\n";
  const LabelledCloud n = readCloudFile(dir.file("n.xyz"));
  ASSERT_TRUE(n.hasNormals());
  EXPECT_FALSE(n.hasLabels());
  EXPECT_EQ(n.normals[1], Eigen::Vector3f(0.6f, 0, -0.8f));
  // Six columns of colours: points only. Unnormalised normals (a negative component): normals.
  std::ofstream(dir.file("c.xyz")) << "0 0 0 255 128 0\n1 0 0 10 20 30\n";
  EXPECT_FALSE(readCloudFile(dir.file("c.xyz")).hasNormals());
  std::ofstream(dir.file("u.pwn")) << "0 0 0 0 0 2\n1 0 0 -3 0 0\n";
  EXPECT_TRUE(readCloudFile(dir.file("u.pwn")).hasNormals());
  // Seven: normals and a label.
  std::ofstream(dir.file("s.xyz")) << "0 0 0 0 0 1 4\n1 0 0 1 0 0 5\n";
  const LabelledCloud s7 = readCloudFile(dir.file("s.xyz"));
  ASSERT_TRUE(s7.hasNormals() && s7.hasLabels());
  EXPECT_EQ(s7.labels[1], 5);
  EXPECT_EQ(selectIndices(s7, 5), std::vector<std::size_t>{1});
  // A header names the columns (CloudCompare's "//" included); the label is the named field.
  std::ofstream(dir.file("h.txt")) << "//X Y Z R G B Intensity segment\n0 0 0 1 2 3 0.5 7\n1 2 3 4 5 6 0.1 8\n";
  const LabelledCloud h = readCloudFile(dir.file("h.txt"), "segment");
  EXPECT_FALSE(h.hasNormals());
  ASSERT_EQ(h.labels, (std::vector<std::int64_t>{7, 8}));
  EXPECT_EQ(h.points[1], Eigen::Vector3f(1, 2, 3));
  std::ofstream(dir.file("hn.xyz")) << "label nx ny nz x y z\n3 0 0 1 9 8 7\n";
  const LabelledCloud hn = readCloudFile(dir.file("hn.xyz"));
  EXPECT_EQ(hn.points[0], Eigen::Vector3f(9, 8, 7));
  EXPECT_EQ(hn.normals[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(hn.labels[0], 3);
  // A first row of NaN is data, not a header; other counts are refused naming what is read.
  std::ofstream(dir.file("nan.xyz")) << "nan nan nan\n1 2 3\n";
  EXPECT_EQ(readCloudFile(dir.file("nan.xyz")).points.size(), 2u);
  std::ofstream(dir.file("five.xyz")) << "0 0 0 1 2\n";
  expectRuntimeError([&] { readCloudFile(dir.file("five.xyz")); }, "expected 3, 4, 6 or 7 columns");
  std::ofstream(dir.file("noxyz.xyz")) << "a b c\n1 2 3\n";
  expectRuntimeError([&] { readCloudFile(dir.file("noxyz.xyz")); }, "names no x, y and z columns");
  // PLY: nx ny nz of the vertex element.
  std::ofstream(dir.file("n.ply")) << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                                      "end_header\n1 2 3 0 1 0\n";
  const LabelledCloud p = readCloudFile(dir.file("n.ply"));
  ASSERT_TRUE(p.hasNormals());
  EXPECT_EQ(p.normals[0], Eigen::Vector3f(0, 1, 0));
}

}  // namespace
}  // namespace swap::io
