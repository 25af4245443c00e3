#include "meshing/mesh_topology.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace swap::meshing {
namespace {

struct EdgeEntry {
  std::uint64_t key;  // (min vertex << 32) | max vertex
  std::uint32_t face;
  std::uint8_t slot;  // edge k = (face[k], face[(k+1)%3])
};

std::vector<EdgeEntry> sortedEdges(const Mesh& mesh) {
  std::vector<EdgeEntry> edges;
  edges.reserve(mesh.faces.size() * 3);
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    for (std::uint8_t k = 0; k < 3; ++k) {
      const std::uint64_t a = mesh.faces[f][k];
      const std::uint64_t b = mesh.faces[f][(k + 1) % 3];
      edges.push_back({(std::min(a, b) << 32) | std::max(a, b), f, k});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeEntry& l, const EdgeEntry& r) {
    return l.key != r.key ? l.key < r.key : l.face < r.face;
  });
  return edges;
}

// Calls fn(first, last) for each run of equal keys.
template <typename Fn>
void forEachEdgeGroup(const std::vector<EdgeEntry>& edges, Fn fn) {
  std::size_t begin = 0;
  while (begin < edges.size()) {
    std::size_t end = begin + 1;
    while (end < edges.size() && edges[end].key == edges[begin].key) ++end;
    fn(begin, end);
    begin = end;
  }
}

// True when face contains the directed edge a->b.
bool hasDirectedEdge(const Face& face, std::uint32_t a, std::uint32_t b) {
  for (int k = 0; k < 3; ++k) {
    if (face[k] == a && face[(k + 1) % 3] == b) return true;
  }
  return false;
}

void flipFace(Face& face, std::array<std::int32_t, 3>& neighbours) {
  // (v0,v1,v2) -> (v0,v2,v1): new edge 0 is old edge 2, new edge 2 is old edge 0.
  std::swap(face[1], face[2]);
  std::swap(neighbours[0], neighbours[2]);
}

Eigen::Vector3f rawNormal(const Mesh& mesh, std::size_t f) {
  const Face& face = mesh.faces[f];
  const Eigen::Vector3f& a = mesh.vertices[face[0]];
  return 0.5f * (mesh.vertices[face[1]] - a).cross(mesh.vertices[face[2]] - a);  // length = area
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace

std::vector<std::array<std::int32_t, 3>> faceNeighbours(const Mesh& mesh) {
  std::vector<std::array<std::int32_t, 3>> neighbours(mesh.faces.size(), {-1, -1, -1});
  const std::vector<EdgeEntry> edges = sortedEdges(mesh);
  forEachEdgeGroup(edges, [&](std::size_t begin, std::size_t end) {
    if (end - begin != 2) return;  // boundary or non-manifold: no unique neighbour
    const EdgeEntry& a = edges[begin];
    const EdgeEntry& b = edges[begin + 1];
    if (a.face == b.face) return;  // degenerate face using an edge twice
    neighbours[a.face][a.slot] = static_cast<std::int32_t>(b.face);
    neighbours[b.face][b.slot] = static_cast<std::int32_t>(a.face);
  });
  return neighbours;
}

OrientationStats orientFaces(Mesh& mesh, const std::vector<Eigen::Vector3f>& vertex_view_dirs) {
  OrientationStats stats;
  const bool have_dirs = vertex_view_dirs.size() == mesh.vertices.size();
  auto neighbours = faceNeighbours(mesh);
  std::vector<std::int32_t> component(mesh.faces.size(), -1);
  std::vector<std::uint32_t> queue;
  std::vector<std::uint32_t> members;

  for (std::uint32_t seed = 0; seed < mesh.faces.size(); ++seed) {
    if (component[seed] >= 0) continue;
    const auto id = static_cast<std::int32_t>(stats.components++);
    bool orientable = true;
    members.clear();
    queue.assign(1, seed);
    component[seed] = id;
    // Breadth-first propagation of the seed's winding across manifold edges.
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t f = queue[head];
      members.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const std::int32_t g = neighbours[f][k];
        if (g < 0) continue;
        const std::uint32_t a = mesh.faces[f][k];
        const std::uint32_t b = mesh.faces[f][(k + 1) % 3];
        const bool same_direction = hasDirectedEdge(mesh.faces[g], a, b);  // consistent faces run b->a
        if (component[g] < 0) {
          if (same_direction) {
            flipFace(mesh.faces[g], neighbours[g]);
            ++stats.flipped_faces;
          }
          component[g] = id;
          queue.push_back(static_cast<std::uint32_t>(g));
        } else if (same_direction) {
          orientable = false;
        }
      }
    }

    auto viewVote = [&](std::uint32_t f) {
      if (!have_dirs) return 0.0;
      const Face& face = mesh.faces[f];
      const Eigen::Vector3f dirs = vertex_view_dirs[face[0]] + vertex_view_dirs[face[1]] + vertex_view_dirs[face[2]];
      return static_cast<double>(rawNormal(mesh, f).dot(dirs));
    };

    if (!orientable) {
      // No consistent winding exists: orient each face by its own vertices' view directions.
      ++stats.non_orientable_components;
      for (std::uint32_t f : members) {
        if (viewVote(f) < 0.0) {
          flipFace(mesh.faces[f], neighbours[f]);
          ++stats.flipped_faces;
        }
      }
      continue;
    }

    double vote = 0.0;
    double weight = 0.0;
    for (std::uint32_t f : members) {
      const double v = viewVote(f);
      vote += v;
      weight += std::abs(v);
    }
    bool flip = false;
    if (weight > 0.0 && std::abs(vote) > 0.05 * weight) {
      flip = vote < 0.0;
      ++stats.oriented_by_views;
    } else {
      // No usable sensor evidence: closed -> positive signed volume, open -> away from centroid.
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (std::uint32_t f : members) centre += mesh.faceCentroid(f).cast<double>();
      centre /= static_cast<double>(members.size());
      double measure = 0.0;
      for (std::uint32_t f : members) {
        const Eigen::Vector3d offset = mesh.faceCentroid(f).cast<double>() - centre;
        measure += rawNormal(mesh, f).cast<double>().dot(offset);  // 3x signed volume for closed meshes
      }
      flip = measure < 0.0;
      ++stats.oriented_by_geometry;
    }
    if (flip) {
      for (std::uint32_t f : members) flipFace(mesh.faces[f], neighbours[f]);
      stats.flipped_faces += members.size();
    }
  }
  computeFaceNormals(mesh);
  return stats;
}

BoundaryAnalysis analyseBoundary(const Mesh& mesh, const HoleParams& params) {
  if (!(params.min_perimeter_m >= 0.0) || !std::isfinite(params.min_perimeter_m)) {
    throw std::invalid_argument("HoleParams.min_perimeter_m must be finite and >= 0");
  }
  BoundaryAnalysis result;
  const std::vector<EdgeEntry> edges = sortedEdges(mesh);
  forEachEdgeGroup(edges, [&](std::size_t begin, std::size_t end) {
    if (end - begin > 2) ++result.non_manifold_edges;
    if (end - begin != 1) return;
    const EdgeEntry& e = edges[begin];
    const Face& face = mesh.faces[e.face];
    result.boundary_edges.push_back({face[e.slot], face[(e.slot + 1) % 3], e.face});
  });

  UnionFind sets(mesh.vertices.size());
  for (const BoundaryEdge& e : result.boundary_edges) sets.unite(e.v0, e.v1);
  std::unordered_map<std::uint32_t, std::size_t> hole_of_root;
  std::vector<Hole> all;
  std::unordered_map<std::uint32_t, int> degree;
  for (std::uint32_t i = 0; i < result.boundary_edges.size(); ++i) {
    const BoundaryEdge& e = result.boundary_edges[i];
    const std::uint32_t root = sets.find(e.v0);
    auto [it, inserted] = hole_of_root.try_emplace(root, all.size());
    if (inserted) all.emplace_back();
    Hole& hole = all[it->second];
    const Eigen::Vector3f& a = mesh.vertices[e.v0];
    const Eigen::Vector3f& b = mesh.vertices[e.v1];
    const double length = (b - a).norm();
    hole.edges.push_back(i);
    hole.faces.push_back(e.face);
    hole.perimeter_m += length;
    hole.centroid += static_cast<float>(length) * 0.5f * (a + b);
    ++degree[e.v0];
    ++degree[e.v1];
  }
  for (Hole& hole : all) {
    if (hole.perimeter_m > 0.0) {
      hole.centroid /= static_cast<float>(hole.perimeter_m);
    } else {
      hole.centroid = mesh.vertices[result.boundary_edges[hole.edges.front()].v0];
    }
    std::sort(hole.faces.begin(), hole.faces.end());
    hole.faces.erase(std::unique(hole.faces.begin(), hole.faces.end()), hole.faces.end());
    hole.closed_loop = std::all_of(hole.edges.begin(), hole.edges.end(), [&](std::uint32_t i) {
      const BoundaryEdge& e = result.boundary_edges[i];
      return degree[e.v0] == 2 && degree[e.v1] == 2;
    });
    if (hole.perimeter_m < params.min_perimeter_m || hole.edges.size() < params.min_edges) {
      ++result.ignored_gaps;
      result.ignored_gap_edges += hole.edges.size();
    } else {
      result.holes.push_back(std::move(hole));
    }
  }
  std::sort(result.holes.begin(), result.holes.end(),
            [](const Hole& l, const Hole& r) { return l.perimeter_m > r.perimeter_m; });
  return result;
}

}  // namespace swap::meshing
