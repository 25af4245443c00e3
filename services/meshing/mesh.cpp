#include "meshing/mesh.hpp"


namespace swap::meshing {

Eigen::Vector3f Mesh::faceCentroid(std::size_t f) const {
  const Face& face = faces[f];
  return (vertices[face[0]] + vertices[face[1]] + vertices[face[2]]) / 3.0f;
}

float Mesh::faceArea(std::size_t f) const {
  const Face& face = faces[f];
  const Eigen::Vector3f& a = vertices[face[0]];
  return 0.5f * (vertices[face[1]] - a).cross(vertices[face[2]] - a).norm();
}

double Mesh::surfaceArea() const {
  double area = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) area += faceArea(f);
  return area;
}

void computeFaceNormals(Mesh& mesh) {
  mesh.face_normals.resize(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& face = mesh.faces[f];
    const Eigen::Vector3f& a = mesh.vertices[face[0]];
    const Eigen::Vector3f n = (mesh.vertices[face[1]] - a).cross(mesh.vertices[face[2]] - a);
    const float length = n.norm();
    mesh.face_normals[f] = length > 0.0f ? Eigen::Vector3f(n / length) : Eigen::Vector3f::Zero();
  }
}

void removeUnreferencedVertices(Mesh& mesh) {
  constexpr std::uint32_t kUnused = 0xffffffffu;
  std::vector<std::uint32_t> remap(mesh.vertices.size(), kUnused);
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(mesh.vertices.size());
  for (Face& face : mesh.faces) {
    for (std::uint32_t& v : face) {
      if (remap[v] == kUnused) {
        remap[v] = static_cast<std::uint32_t>(kept.size());
        kept.push_back(mesh.vertices[v]);
      }
      v = remap[v];
    }
  }
  mesh.vertices = std::move(kept);
}

Eigen::AlignedBox3f boundingBox(const std::vector<Eigen::Vector3f>& points) {
  Eigen::AlignedBox3f box;  // default-constructed box is empty
  for (const Eigen::Vector3f& p : points) box.extend(p);
  return box;
}

}  // namespace swap::meshing
