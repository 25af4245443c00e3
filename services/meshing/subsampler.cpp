// The only translation unit of meshing that includes PCL: voxel filtering.
// PCL (via boost/core/swap.hpp) before our headers: an unqualified swap() in boost becomes
// ambiguous once our top-level namespace swap is declared.
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/filters/voxel_grid.h>

#include <filesystem>
#include <pcl/point_types.h>

#include "meshing/subsampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace swap::meshing {
namespace {

// PCL refuses (and silently returns the input) above INT32_MAX voxels; keep a margin.
constexpr double kMaxVoxelsPerChunk = static_cast<double>(std::numeric_limits<std::int32_t>::max()) / 2.0;

void filterChunk(const OrientedCloud& cloud, const std::vector<std::size_t>& indices, float leaf, bool with_dirs,
                 OrientedCloud& out) {
  pcl::PointCloud<pcl::PointNormal>::Ptr input(new pcl::PointCloud<pcl::PointNormal>);
  input->reserve(indices.size());
  for (std::size_t i : indices) {
    pcl::PointNormal p;
    p.x = cloud.points[i].x();
    p.y = cloud.points[i].y();
    p.z = cloud.points[i].z();
    const Eigen::Vector3f dir = with_dirs ? cloud.view_dirs[i] : Eigen::Vector3f::Zero();
    p.normal_x = dir.x();
    p.normal_y = dir.y();
    p.normal_z = dir.z();
    p.curvature = 0.0f;
    input->push_back(p);
  }
  pcl::VoxelGrid<pcl::PointNormal> grid;
  grid.setInputCloud(input);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setDownsampleAllData(true);  // average the view directions as well
  pcl::PointCloud<pcl::PointNormal> filtered;
  grid.filter(filtered);
  for (const pcl::PointNormal& p : filtered) {
    out.points.emplace_back(p.x, p.y, p.z);
    if (with_dirs) {
      Eigen::Vector3f dir(p.normal_x, p.normal_y, p.normal_z);
      const float n = dir.norm();
      out.view_dirs.push_back(n > 1e-6f ? Eigen::Vector3f(dir / n) : Eigen::Vector3f::Zero());
    }
  }
}

void filterRecursive(const OrientedCloud& cloud, std::vector<std::size_t>& indices, float leaf, bool with_dirs,
                     OrientedCloud& out, VoxelFilterStats& stats) {
  if (indices.empty()) return;
  Eigen::Vector3f min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f max = -min;
  for (std::size_t i : indices) {
    min = min.cwiseMin(cloud.points[i]);
    max = max.cwiseMax(cloud.points[i]);
  }
  if (voxelIndexCount(min, max, leaf) <= kMaxVoxelsPerChunk) {
    ++stats.chunks;
    filterChunk(cloud, indices, leaf, with_dirs, out);
    return;
  }
  // Split at a grid plane so no voxel straddles two chunks (results equal a single pass).
  int axis = 0;
  (max - min).maxCoeff(&axis);
  const double inv = 1.0 / leaf;
  const std::int64_t lo = static_cast<std::int64_t>(std::floor(min[axis] * inv));
  const std::int64_t hi = static_cast<std::int64_t>(std::floor(max[axis] * inv));
  const std::int64_t split = lo + (hi - lo + 1) / 2;  // lo < split <= hi since hi - lo is large here
  std::vector<std::size_t> left;
  std::vector<std::size_t> right;
  for (std::size_t i : indices) {
    (static_cast<std::int64_t>(std::floor(cloud.points[i][axis] * inv)) < split ? left : right).push_back(i);
  }
  indices.clear();
  indices.shrink_to_fit();
  filterRecursive(cloud, left, leaf, with_dirs, out, stats);
  filterRecursive(cloud, right, leaf, with_dirs, out, stats);
}

}  // namespace

double voxelIndexCount(const Eigen::Vector3f& min, const Eigen::Vector3f& max, float leaf_m) {
  const double inv = 1.0 / leaf_m;
  double count = 1.0;
  for (int a = 0; a < 3; ++a) {
    count *= std::floor(max[a] * inv) - std::floor(min[a] * inv) + 1.0;
  }
  return count;
}

OrientedCloud voxelDownsample(const OrientedCloud& cloud, float leaf_m, VoxelFilterStats* stats) {
  if (!(leaf_m > 0.0f) || !std::isfinite(leaf_m)) {
    throw std::invalid_argument("voxelDownsample: leaf must be finite and > 0");
  }
  const bool with_dirs = !cloud.view_dirs.empty();
  if (with_dirs && cloud.view_dirs.size() != cloud.points.size()) {
    throw std::invalid_argument("voxelDownsample: view_dirs must be empty or match points");
  }
  VoxelFilterStats local;
  OrientedCloud out;
  std::vector<std::size_t> indices;
  indices.reserve(cloud.size());
  // PCL casts floor(x / leaf) to int: coordinates beyond ~2^30 leaves would overflow it.
  const float max_abs = 1.0e9f * leaf_m;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (p.allFinite() && p.cwiseAbs().maxCoeff() < max_abs) {
      indices.push_back(i);
    } else {
      ++local.dropped_points;
    }
  }
  filterRecursive(cloud, indices, leaf_m, with_dirs, out, local);
  if (stats != nullptr) *stats = local;
  return out;
}

OrientedCloud mergeClosePoints(const OrientedCloud& cloud, float radius_m) {
  if (!(radius_m > 0.0f) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("mergeClosePoints: radius must be finite and > 0");
  }
  const bool with_dirs = !cloud.view_dirs.empty();
  if (with_dirs && cloud.view_dirs.size() != cloud.points.size()) {
    throw std::invalid_argument("mergeClosePoints: view_dirs must be empty or match points");
  }
  // Hash grid with cell = radius: candidates are in the 27 neighbouring cells.
  const float inv = 1.0f / radius_m;
  auto cell = [inv](const Eigen::Vector3f& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() * inv)), static_cast<int>(std::floor(p.y() * inv)),
                           static_cast<int>(std::floor(p.z() * inv)));
  };
  auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(c.x() & 0x1fffff) << 42) | (static_cast<std::uint64_t>(c.y() & 0x1fffff) << 21) |
           static_cast<std::uint64_t>(c.z() & 0x1fffff);
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  grid.reserve(cloud.size());
  std::vector<Eigen::Vector3f> sums;
  std::vector<Eigen::Vector3f> dir_sums;
  std::vector<std::uint32_t> counts;
  std::vector<Eigen::Vector3f> means;
  const float radius_sq = radius_m * radius_m;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() * inv > 1.0e6f) continue;  // hash key range
    const Eigen::Vector3i c = cell(p);
    std::int64_t match = -1;
    float best = radius_sq;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (std::uint32_t k : it->second) {
            const float d2 = (means[k] - p).squaredNorm();
            if (d2 < best) {
              best = d2;
              match = k;
            }
          }
        }
    if (match < 0) {
      grid[key(c)].push_back(static_cast<std::uint32_t>(means.size()));
      means.push_back(p);
      sums.push_back(p);
      counts.push_back(1);
      dir_sums.push_back(with_dirs ? cloud.view_dirs[i] : Eigen::Vector3f::Zero());
    } else {
      // The mean moves a little; it stays registered in its original cell, which is fine for a
      // greedy merge (worst case a later point just out of reach is kept separately).
      sums[match] += p;
      ++counts[match];
      means[match] = sums[match] / static_cast<float>(counts[match]);
      if (with_dirs) dir_sums[match] += cloud.view_dirs[i];
    }
  }
  OrientedCloud out;
  out.points = std::move(means);
  if (with_dirs) {
    out.view_dirs.reserve(dir_sums.size());
    for (const Eigen::Vector3f& d : dir_sums) {
      const float n = d.norm();
      out.view_dirs.push_back(n > 1e-6f ? Eigen::Vector3f(d / n) : Eigen::Vector3f::Zero());
    }
  }
  return out;
}

}  // namespace swap::meshing
