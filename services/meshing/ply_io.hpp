// meshing's PLY files: the coloured mesh export (readable by MeshLab) and the persisted clouds,
// written here and read back through io/ply.hpp.
#pragma once

#include "meshing/coverage.hpp"
#include "meshing/mesh.hpp"
#include "meshing/subsampler.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace swap::meshing {

enum class PlyEncoding { kAscii, kBinaryLittleEndian };

/// 8-bit RGB.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

/// Colour of an uninspected face.
constexpr Rgb kUninspectedColour{128, 128, 128};

/// Jet colour map of the viewing distance: blue at 0, through green and yellow, to red at
/// max_distance_m (values beyond are clamped); kUninspectedColour for a non-finite distance.
Rgb distanceColour(float distance_m, float max_distance_m);

/// Writes the mesh with per-face red/green/blue (by best viewing distance, grey when never
/// inspected), plus per-face `inspected` (uchar) and `best_distance` (float, -1 when never inspected).
/// coverage may be null (all grey). Throws std::runtime_error when the file cannot be written.
void writeMeshPly(const std::string& path, const Mesh& mesh, const FaceCoverage* coverage, float colour_max_distance_m,
                  PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);

/// A mesh read back from PLY with its per-face attributes (empty vectors when absent).
struct PlyMesh {
  Mesh mesh;  ///< normals recomputed from the winding
  std::vector<Rgb> face_colours;
  FaceCoverage coverage;
};

/// Reads a triangle mesh (vertex x y z, face vertex_indices / vertex_index). Throws std::runtime_error.
PlyMesh readMeshPly(const std::string& path);

/// Saves a semantic's stored cloud (x y z, view direction as nx ny nz) as binary PLY, for
/// persistence. Throws std::runtime_error when the file cannot be written.
void writeCloudPly(const std::string& path, const OrientedCloud& cloud);

/// Reads a cloud written by writeCloudPly (nx ny nz optional). Throws std::runtime_error.
OrientedCloud readCloudPly(const std::string& path);

}  // namespace swap::meshing
