#include "meshing/cloud_io.hpp"

#include "meshing/ply_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace swap::meshing {

LabelledCloud readPlyCloud(const std::string& path) {
  const PlyData data = readPly(path);
  const PlyElement* vertex = data.element("vertex");
  if (vertex == nullptr) throw std::runtime_error("PLY '" + path + "' has no vertex element");
  const auto* x = vertex->scalar("x");
  const auto* y = vertex->scalar("y");
  const auto* z = vertex->scalar("z");
  if (x == nullptr || y == nullptr || z == nullptr) throw std::runtime_error("PLY '" + path + "': vertex lacks x y z");
  LabelledCloud cloud;
  cloud.points.reserve(vertex->count);
  for (std::size_t i = 0; i < vertex->count; ++i) {
    cloud.points.emplace_back(static_cast<float>((*x)[i]), static_cast<float>((*y)[i]), static_cast<float>((*z)[i]));
  }
  if (const auto* label = vertex->scalar("label")) {
    cloud.labels.reserve(vertex->count);
    for (double value : *label) {
      cloud.labels.push_back(std::isfinite(value) ? static_cast<std::int64_t>(value) : -1);
    }
  }
  return cloud;
}

LabelledCloud readLabelledCloud(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  std::string extension = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == "ply") return readPlyCloud(path);
  if (extension == "pcd") return readPcdCloud(path);
  throw std::runtime_error("unsupported cloud file '" + path + "' (expected .ply or .pcd)");
}

std::vector<Eigen::Vector3f> selectPoints(const LabelledCloud& cloud, std::optional<std::int64_t> label,
                                          std::size_t* dropped_non_finite) {
  if (label.has_value() && !cloud.hasLabels()) {
    throw std::runtime_error("a label was requested but the cloud has no 'label' field");
  }
  std::vector<Eigen::Vector3f> selected;
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (label.has_value() && cloud.labels[i] != *label) continue;
    if (!cloud.points[i].allFinite()) {
      ++dropped;
      continue;
    }
    selected.push_back(cloud.points[i]);
  }
  if (dropped_non_finite != nullptr) *dropped_non_finite = dropped;
  return selected;
}

}  // namespace swap::meshing
