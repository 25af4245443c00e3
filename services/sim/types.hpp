// Basic types shared by the simulator core: poses, the triangle soup, errors.
#pragma once

#include "io/mesh_file.hpp"
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace swap::sim {

/// Flat-vehicle pose: position in metres (world frame, z up) and yaw in radians about +z.
struct Pose4 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double yaw = 0.0;

  Eigen::Vector3d position() const { return {x, y, z}; }
  /// Body-to-world transform (x forward, y left, z up).
  Eigen::Isometry3d toIsometry() const;
  static Pose4 fromPositionYaw(const Eigen::Vector3d& p, double yaw) { return {p.x(), p.y(), p.z(), yaw}; }
};

/// A triangle mesh in its own frame (shapes and loaded mesh files before placement).
struct IndexedMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside

  /// Appends another mesh, offsetting its indices.
  void append(const IndexedMesh& other);
  /// Surface area in m^2.
  double area() const;
  /// Signed enclosed volume (positive for a closed mesh with outward normals).
  double signedVolume() const;
};

/// All world geometry as one list of triangles; each triangle knows its object and semantic id.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside
  std::vector<uint32_t> triangle_object;           ///< index into World::objects
  std::vector<int32_t> triangle_semantic;          ///< 0 = not a semantic

  size_t size() const { return triangles.size(); }
  /// Corner k (0..2) of triangle t.
  const Eigen::Vector3d& corner(size_t t, int k) const { return vertices[triangles[t][k]]; }
  /// Unit outward normal of triangle t (zero for a degenerate triangle).
  Eigen::Vector3d normal(size_t t) const;
  double area(size_t t) const;
};

/// A world file could not be read or is invalid; the message names file, object and key.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A mesh file could not be read; the message names the file and line or element.
using MeshFileError = io::MeshFileError;

/// Wraps an angle to (-pi, pi].
double wrapAngle(double a);

}  // namespace swap::sim
