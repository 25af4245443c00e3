// Triangle mesh files: OFF, PLY (through io/ply.hpp) and OBJ. Polygons are fan-triangulated and
// face orientation is kept as in the file; every index is range-checked and every vertex finite.
#pragma once

#include "io/ply.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace swap::io {

/// A mesh file that cannot be read; the message names the file and the problem.
struct MeshFileError : FormatError {
  using FormatError::FormatError;
};

/// Vertices and counter-clockwise triangles as a file gave them.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// By extension (.off, .ply, .obj, case-insensitive). Throws MeshFileError.
TriangleMesh readMeshFile(const std::string& path);
/// Parsers over file contents; `name` is only used in error messages. Throw MeshFileError.
TriangleMesh parseOff(const std::string& contents, const std::string& name);
TriangleMesh parsePlyMesh(const std::string& contents, const std::string& name);
TriangleMesh parseObj(const std::string& contents, const std::string& name);

}  // namespace swap::io
