#include "planner/graph.hpp"

#include <algorithm>

namespace swap::planner {

std::vector<int> Graph::near(const core::Vec3& p, double radius) const {
  std::vector<std::pair<double, int>> hits;
  const double r2 = radius * radius;
  for (int v = 0; v < size(); ++v) {
    const double d2 = (positions_[v] - p).squaredNorm();
    if (d2 <= r2) hits.emplace_back(d2, v);
  }
  std::sort(hits.begin(), hits.end());
  std::vector<int> out;
  out.reserve(hits.size());
  for (const auto& h : hits) out.push_back(h.second);
  return out;
}

int Graph::nearest(const core::Vec3& p) const {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int v = 0; v < size(); ++v) {
    const double d2 = (positions_[v] - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = v;
    }
  }
  return best;
}

std::vector<int> ShortestPaths::pathTo(int v) const {
  std::vector<int> path;
  if (v < 0 || v >= static_cast<int>(distance.size()) || !reachable(v)) return path;
  for (int u = v; u != -1; u = parent[u]) path.push_back(u);
  std::reverse(path.begin(), path.end());
  return path;
}

ShortestPaths dijkstra(const Graph& graph, int source) {
  const int n = graph.size();
  ShortestPaths sp{std::vector<double>(n, std::numeric_limits<double>::infinity()), std::vector<int>(n, -1)};
  if (source < 0 || source >= n) return sp;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  sp.distance[source] = 0;
  queue.push({0, source});
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > sp.distance[u]) continue;
    for (const auto& e : graph.edges(u)) {
      const double nd = d + e.length;
      if (nd < sp.distance[e.to]) {
        sp.distance[e.to] = nd;
        sp.parent[e.to] = u;
        queue.push({nd, e.to});
      }
    }
  }
  return sp;
}

}  // namespace swap::planner
