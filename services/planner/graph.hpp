#pragma once
// An undirected graph of robot positions with straight, collision-checked edges, and Dijkstra.

#include <cstdint>
#include <limits>
#include <queue>
#include <vector>

#include "core/geometry.hpp"

namespace swap::planner {

class Graph {
 public:
  struct Edge {
    int to;
    double length;
  };

  int addVertex(const core::Vec3& p) {
    positions_.push_back(p);
    edges_.emplace_back();
    return static_cast<int>(positions_.size()) - 1;
  }
  void addEdge(int a, int b) {
    const double d = (positions_[a] - positions_[b]).norm();
    edges_[a].push_back({b, d});
    edges_[b].push_back({a, d});
  }
  bool hasEdge(int a, int b) const {
    for (const auto& e : edges_[a])
      if (e.to == b) return true;
    return false;
  }
  int size() const { return static_cast<int>(positions_.size()); }
  const core::Vec3& position(int v) const { return positions_[v]; }
  const std::vector<Edge>& edges(int v) const { return edges_[v]; }

  /// Vertices within `radius` of p, nearest first (linear scan: graphs here hold hundreds of vertices).
  std::vector<int> near(const core::Vec3& p, double radius) const;
  /// The nearest vertex, or -1 for an empty graph.
  int nearest(const core::Vec3& p) const;

 private:
  std::vector<core::Vec3> positions_;
  std::vector<std::vector<Edge>> edges_;
};

/// Shortest paths from one source.
struct ShortestPaths {
  std::vector<double> distance;  ///< +inf where unreachable
  std::vector<int> parent;       ///< -1 at the source and where unreachable

  bool reachable(int v) const { return distance[v] < std::numeric_limits<double>::infinity(); }
  /// Vertices from the source to `v` (empty if unreachable).
  std::vector<int> pathTo(int v) const;
};

ShortestPaths dijkstra(const Graph& graph, int source);

}  // namespace swap::planner
