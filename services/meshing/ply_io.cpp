#include "meshing/ply_io.hpp"

#include "io/ply.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace swap::meshing {

using io::hostIsLittleEndian;
using io::PlyData;
using io::PlyElement;
using io::readPly;

Rgb distanceColour(float distance_m, float max_distance_m) {
  if (!std::isfinite(distance_m) || !(max_distance_m > 0.0f)) return kUninspectedColour;
  const float t = std::clamp(distance_m / max_distance_m, 0.0f, 1.0f);
  auto channel = [](float x) {
    return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(1.5f - std::abs(x), 0.0f, 1.0f)));
  };
  return Rgb{channel(4.0f * t - 3.0f), channel(4.0f * t - 2.0f), channel(4.0f * t - 1.0f)};
}

void writeMeshPly(const std::string& path, const Mesh& mesh, const FaceCoverage* coverage, float colour_max_distance_m,
                  PlyEncoding encoding) {
  if (coverage != nullptr && coverage->size() != mesh.faces.size()) {
    throw std::invalid_argument("writeMeshPly: coverage size does not match the faces");
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write PLY file '" + path + "'");
  const bool binary = encoding == PlyEncoding::kBinaryLittleEndian;
  out.precision(std::numeric_limits<float>::max_digits10);  // ascii round trip is exact
  if (binary && !hostIsLittleEndian()) throw std::runtime_error("writeMeshPly: binary output needs a little-endian host");
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
      << "comment swap_meshing semantic mesh; face colour = best camera viewing distance (grey: not inspected)\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.faces.size() << "\n"
      << "property list uchar int vertex_indices\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "property uchar inspected\nproperty float best_distance\n"
      << "end_header\n";
  auto put = [&out](const auto& value) { out.write(reinterpret_cast<const char*>(&value), sizeof(value)); };
  for (const Eigen::Vector3f& v : mesh.vertices) {
    if (binary) {
      put(v.x());
      put(v.y());
      put(v.z());
    } else {
      out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const bool inspected = coverage != nullptr && coverage->inspected[f] != 0;
    const float distance = inspected ? coverage->best_distance_m[f] : -1.0f;
    const Rgb colour = inspected ? distanceColour(distance, colour_max_distance_m) : kUninspectedColour;
    if (binary) {
      put(std::uint8_t{3});
      for (std::uint32_t v : mesh.faces[f]) put(static_cast<std::int32_t>(v));
      put(colour.r);
      put(colour.g);
      put(colour.b);
      put(static_cast<std::uint8_t>(inspected ? 1 : 0));
      put(distance);
    } else {
      out << "3 " << mesh.faces[f][0] << ' ' << mesh.faces[f][1] << ' ' << mesh.faces[f][2] << ' '
          << int{colour.r} << ' ' << int{colour.g} << ' ' << int{colour.b} << ' ' << (inspected ? 1 : 0) << ' '
          << distance << '\n';
    }
  }
  if (!out) throw std::runtime_error("error while writing PLY file '" + path + "'");
}

void writeCloudPly(const std::string& path, const OrientedCloud& cloud) {
  const bool with_dirs = !cloud.view_dirs.empty();
  if (with_dirs && cloud.view_dirs.size() != cloud.points.size()) {
    throw std::invalid_argument("writeCloudPly: view_dirs must be empty or match points");
  }
  if (!hostIsLittleEndian()) throw std::runtime_error("writeCloudPly: needs a little-endian host");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write PLY file '" + path + "'");
  out << "ply\nformat binary_little_endian 1.0\ncomment swap_meshing semantic cloud; n = unit direction toward the sensor\n"
      << "element vertex " << cloud.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_dirs) out << "property float nx\nproperty float ny\nproperty float nz\n";
  out << "end_header\n";
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out.write(reinterpret_cast<const char*>(cloud.points[i].data()), 3 * sizeof(float));
    if (with_dirs) out.write(reinterpret_cast<const char*>(cloud.view_dirs[i].data()), 3 * sizeof(float));
  }
  if (!out) throw std::runtime_error("error while writing PLY file '" + path + "'");
}

OrientedCloud readCloudPly(const std::string& path) {
  const PlyData data = readPly(path);
  const PlyElement* vertex = data.element("vertex");
  if (vertex == nullptr) throw std::runtime_error("PLY '" + path + "' has no vertex element");
  const auto* x = vertex->scalar("x");
  const auto* y = vertex->scalar("y");
  const auto* z = vertex->scalar("z");
  if (x == nullptr || y == nullptr || z == nullptr) throw std::runtime_error("PLY '" + path + "': vertex lacks x y z");
  const auto* nx = vertex->scalar("nx");
  const auto* ny = vertex->scalar("ny");
  const auto* nz = vertex->scalar("nz");
  const bool with_dirs = nx != nullptr && ny != nullptr && nz != nullptr;
  OrientedCloud cloud;
  for (std::size_t i = 0; i < vertex->count; ++i) {
    cloud.points.emplace_back(static_cast<float>((*x)[i]), static_cast<float>((*y)[i]), static_cast<float>((*z)[i]));
    if (with_dirs) {
      cloud.view_dirs.emplace_back(static_cast<float>((*nx)[i]), static_cast<float>((*ny)[i]), static_cast<float>((*nz)[i]));
    }
  }
  return cloud;
}

PlyMesh readMeshPly(const std::string& path) {
  const PlyData data = readPly(path);
  const PlyElement* vertex = data.element("vertex");
  const PlyElement* face = data.element("face");
  if (vertex == nullptr || face == nullptr) throw std::runtime_error("PLY '" + path + "' has no vertex or face element");
  const auto* x = vertex->scalar("x");
  const auto* y = vertex->scalar("y");
  const auto* z = vertex->scalar("z");
  if (x == nullptr || y == nullptr || z == nullptr) throw std::runtime_error("PLY '" + path + "': vertex lacks x y z");
  const auto* indices = face->list("vertex_indices");
  if (indices == nullptr) indices = face->list("vertex_index");
  if (indices == nullptr) throw std::runtime_error("PLY '" + path + "': face lacks vertex_indices");

  PlyMesh result;
  for (std::size_t i = 0; i < vertex->count; ++i) {
    result.mesh.vertices.emplace_back(static_cast<float>((*x)[i]), static_cast<float>((*y)[i]), static_cast<float>((*z)[i]));
  }
  for (const auto& polygon : *indices) {
    for (std::int64_t v : polygon) {
      if (v < 0 || static_cast<std::size_t>(v) >= vertex->count) {
        throw std::runtime_error("PLY '" + path + "': face index out of range");
      }
    }
    // Fan-triangulate polygons so quads from other tools read too.
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      result.mesh.faces.push_back({static_cast<std::uint32_t>(polygon[0]), static_cast<std::uint32_t>(polygon[k]),
                                   static_cast<std::uint32_t>(polygon[k + 1])});
    }
  }
  computeFaceNormals(result.mesh);
  const auto* red = face->scalar("red");
  const auto* green = face->scalar("green");
  const auto* blue = face->scalar("blue");
  const bool triangles_only = result.mesh.faces.size() == face->count;
  if (red != nullptr && green != nullptr && blue != nullptr && triangles_only) {
    for (std::size_t f = 0; f < face->count; ++f) {
      result.face_colours.push_back({static_cast<std::uint8_t>((*red)[f]), static_cast<std::uint8_t>((*green)[f]),
                                     static_cast<std::uint8_t>((*blue)[f])});
    }
  }
  const auto* inspected = face->scalar("inspected");
  const auto* distance = face->scalar("best_distance");
  if (inspected != nullptr && distance != nullptr && triangles_only) {
    result.coverage.reset(face->count);
    for (std::size_t f = 0; f < face->count; ++f) {
      if ((*inspected)[f] != 0.0) {
        result.coverage.inspected[f] = 1;
        result.coverage.best_distance_m[f] = static_cast<float>((*distance)[f]);
      }
    }
  }
  return result;
}

}  // namespace swap::meshing
