// Reading labelled point clouds (PLY and PCD) for the offline mode and tools.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swap::meshing {

/// Points with an optional per-point integer label (semantic id).
struct LabelledCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::int64_t> labels;  ///< empty when the file has no label field
  bool hasLabels() const { return !labels.empty(); }
};

/// Reads x y z [label] from an ascii or binary PLY file. Throws std::runtime_error on bad files.
LabelledCloud readPlyCloud(const std::string& path);
/// Reads x y z [label] from a PCD file via PCL io, once checkPcdHeader accepted it. Throws
/// std::runtime_error on bad files.
LabelledCloud readPcdCloud(const std::string& path);
/// Checks a PCD header line by line as the format defines it (VERSION, FIELDS, SIZE, TYPE, COUNT,
/// WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA in this order, consistent counts) before PCL reads the
/// file: PCL's reader crashes on some malformed headers. Throws std::runtime_error naming the line.
void checkPcdHeader(const std::string& path);
/// Dispatches on the extension (.ply / .pcd, case-insensitive). Throws std::runtime_error.
LabelledCloud readLabelledCloud(const std::string& path);

/// Points with the given label (all points when label is empty); throws std::runtime_error when
/// a label is requested but the cloud has no label field. Non-finite points are dropped and
/// counted in *dropped_non_finite.
std::vector<Eigen::Vector3f> selectPoints(const LabelledCloud& cloud, std::optional<std::int64_t> label,
                                          std::size_t* dropped_non_finite = nullptr);

}  // namespace swap::meshing
