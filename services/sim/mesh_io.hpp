// Loaders for triangle mesh files: OFF, PLY (ascii, binary little and big endian) and OBJ.
#pragma once

#include "sim/types.hpp"

#include <string>

namespace swap::sim {

/// Loads a mesh by extension (.off, .ply, .obj, case-insensitive); polygons are fan-triangulated,
/// face orientation is kept as in the file. Throws MeshFileError naming the file and the problem.
IndexedMesh loadMeshFile(const std::string& path);

/// Parsers over file contents; `name` is only used in error messages.
IndexedMesh parseOff(const std::string& contents, const std::string& name);
IndexedMesh parsePly(const std::string& contents, const std::string& name);
IndexedMesh parseObj(const std::string& contents, const std::string& name);

}  // namespace swap::sim
