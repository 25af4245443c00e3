// Labelled point clouds from files: PLY (io/ply.hpp), PCD (PCL's reader, in cloud_pcd.cpp only,
// after checkPcdHeader) and XYZ text. The label is an integer field named by the caller
// ("label" by default; scanners and segmenters also write "segment_index", "class", ...).
#pragma once

#include "io/ply.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swap::io {

/// Points with an optional per-point integer label (semantic id) and optional normals.
struct LabelledCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::int64_t> labels;    ///< empty when the file has no label field
  std::vector<Eigen::Vector3f> normals;  ///< empty when the file has none (PLY nx ny nz, PCD normal_x ..., XYZ below)
  bool hasLabels() const { return !labels.empty(); }
  bool hasNormals() const { return !normals.empty(); }
};

/// By extension: .ply, .pcd, .xyz (or .txt, or CGAL's points-with-normals .pwn); `label_field` names the label property of PLY and
/// PCD files (XYZ: the column of that name in a header line, else the last of 4 or 7 columns).
/// Throws FormatError naming the file and the problem.
LabelledCloud readCloudFile(const std::string& path, const std::string& label_field = "label");
/// x y z [label_field] [nx ny nz] of a PLY file's vertex element.
LabelledCloud readPlyCloud(const std::string& path, const std::string& label_field = "label");
/// x y z [label_field] of a PCD file (ascii, binary or binary_compressed; any numeric field type;
/// ascii bodies are read here, one point per line, the others by PCL).
LabelledCloud readPcdCloud(const std::string& path, const std::string& label_field = "label");
/// XYZ text: one point per line (whitespace or commas; '#' comments). An optional first line names
/// the columns ("x y z nx ny nz label", CloudCompare's "//X Y Z R G B"; the label is the column
/// named `label_field`, normals nx ny nz or normal_x ...). Without names: 3 columns x y z, 4 x y z
/// label, 6 x y z and three more, 7 the same and a label; the three are normals when every row's
/// are of unit length (as CGAL writes them) or any is negative, else colours (ignored). `name`
/// for errors.
LabelledCloud parseXyzCloud(const std::string& contents, const std::string& name, const std::string& label_field = "label");
/// A PCD header as checkPcdHeader read it.
struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<std::uint32_t> counts;  ///< values per field (COUNT; 1 each when absent)
  std::uint64_t points = 0;           ///< WIDTH x HEIGHT
  std::string data;                   ///< ascii, binary or binary_compressed
  std::uint64_t data_offset = 0;      ///< where the data begin in the file
};
/// Checks a PCD header line by line as the format defines it (VERSION, FIELDS, SIZE, TYPE, COUNT,
/// WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA in this order, consistent counts) before PCL reads the
/// file: PCL's reader crashes on some malformed headers. Throws FormatError naming the line.
PcdHeader checkPcdHeader(const std::string& path);
/// A label value as an integer; -1 for a value that is not finite or beyond 2^53.
std::int64_t toLabel(double value);

/// Points with the given label (all points when label is empty); FormatError when a label is
/// requested but the cloud has no label field. Non-finite points are dropped and counted in
/// *dropped_non_finite.
std::vector<Eigen::Vector3f> selectPoints(const LabelledCloud& cloud, std::optional<std::int64_t> label,
                                          std::size_t* dropped_non_finite = nullptr);
/// The same selection as indices into the cloud (for its normals).
std::vector<std::size_t> selectIndices(const LabelledCloud& cloud, std::optional<std::int64_t> label,
                                       std::size_t* dropped_non_finite = nullptr);

}  // namespace swap::io
