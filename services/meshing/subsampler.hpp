// Voxel-grid subsampling (PCL VoxelGrid inside subsampler.cpp, the only TU that includes PCL).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace swap::meshing {

/// Points with an optional unit "toward the sensor" direction per point (same length or empty).
struct OrientedCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> view_dirs;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

/// What the voxel filter did, for diagnostics and tests.
struct VoxelFilterStats {
  std::size_t chunks = 0;          ///< VoxelGrid calls; > 1 when the extent overflowed PCL's 2^31 voxel index
  std::size_t dropped_points = 0;  ///< non-finite or too far from the origin for a 32-bit voxel index
};

/// One centroid per occupied leaf-sized voxel (grid anchored at the origin, so results are
/// stable as the cloud grows). View directions are averaged and re-normalised per voxel.
/// Clouds whose extent would overflow PCL's 32-bit voxel index (PCL then silently returns its
/// input unfiltered) are split along grid planes into chunks that each fit.
/// Throws std::invalid_argument for leaf <= 0 / non-finite or mismatched view_dirs.
OrientedCloud voxelDownsample(const OrientedCloud& cloud, float leaf_m, VoxelFilterStats* stats = nullptr);

/// Merges points closer than radius_m (greedy, in input order) into their running mean, with
/// view directions summed and re-normalised. Applied after the voxel grid it removes the pairs of
/// centroids a surface produces when it runs along a voxel boundary plane (noise splits it over
/// two voxel layers, and AFSR would then mesh a steep zig-zag with wrong normals).
/// Throws std::invalid_argument for radius <= 0 / non-finite or mismatched view_dirs.
OrientedCloud mergeClosePoints(const OrientedCloud& cloud, float radius_m);

/// Number of voxels PCL would index for points inside [min, max] with this leaf.
double voxelIndexCount(const Eigen::Vector3f& min, const Eigen::Vector3f& max, float leaf_m);

}  // namespace swap::meshing
