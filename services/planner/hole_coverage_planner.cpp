#include "planner/hole_coverage_planner.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "planner/camera_model.hpp"

namespace swap::planner {

void HoleCoverageParams::validate() const {
  if (!(d_v_max > d_v_min && d_v_min > 0)) throw std::invalid_argument("need 0 < d_v_min < d_v_max");
  if (!(theta_h_max > 0 && theta_h_max <= M_PI)) throw std::invalid_argument("theta_h_max must be in (0, pi]");
  if (!(sensor_vfov > 0 && sensor_vfov <= M_PI)) throw std::invalid_argument("sensor_vfov must be in (0, pi]");
  if (samples_per_edge < 1 || max_edges < 1 || graph_vertices < 2) throw std::invalid_argument("counts must be >= 1");
  if (!(edge_max > 0 && speed > 0)) throw std::invalid_argument("edge_max and speed must be > 0");
}

double holeViewingAngle(const SemanticModel& s, const BoundaryEdge& e, const core::Vec3& viewpoint) {
  const core::Vec3 a = s.vertices[e.v0], b = s.vertices[e.v1];
  const core::Vec3 mid = 0.5 * (a + b);
  const core::Vec3 n = s.normal(e.face);
  // In the face plane, perpendicular to the edge, pointing away from the face's interior.
  core::Vec3 tangent = (b - a).cross(n);
  const core::Vec3 to_face = s.centroid(e.face) - mid;
  if (tangent.dot(to_face) > 0) tangent = -tangent;
  const core::Vec3 to_view = viewpoint - mid;
  if (tangent.norm() < 1e-12 || to_view.norm() < 1e-12) return M_PI;
  return std::acos(std::clamp(tangent.normalized().dot(to_view.normalized()), -1.0, 1.0));
}

HoleCoveragePlanner::HoleCoveragePlanner(const HoleCoverageParams& params, const CollisionParams& collision)
    : params_(params), collision_(collision), rng_(params.seed) {
  params.validate();
  collision.validate();
}

HoleCoverageResult HoleCoveragePlanner::plan(const OccupancyGrid& grid, const SemanticModel& semantic,
                                             const core::Vec3& robot, double robot_yaw) {
  const auto started = std::chrono::steady_clock::now();
  HoleCoverageResult result;
  auto done = [&](PlanOutcome o, const std::string& why) { return finishPlan(result, o, why, started); };
  if (const auto problem = semantic.validate(); !problem.empty()) return done(PlanOutcome::kNoPath, "semantic mesh: " + problem);
  if (semantic.hole_edges.empty()) return done(PlanOutcome::kNoGain, "no boundary edges above the hole threshold");

  // Edges to serve this step, evenly spread when there are many.
  std::vector<size_t> edges;
  const size_t stride = std::max<size_t>(1, semantic.hole_edges.size() / params_.max_edges);
  for (size_t i = 0; i < semantic.hole_edges.size(); i += stride) edges.push_back(i);
  result.boundary_edges = semantic.hole_edges.size();
  auto midpoint = [&](size_t e) {
    const auto& be = semantic.hole_edges[e];
    return core::Vec3(0.5 * (semantic.vertices[be.v0] + semantic.vertices[be.v1]));
  };

  core::Aabb region{robot, robot};
  for (size_t e : edges) {
    region.min = region.min.cwiseMin(midpoint(e) - core::Vec3::Constant(params_.d_v_max));
    region.max = region.max.cwiseMax(midpoint(e) + core::Vec3::Constant(params_.d_v_max));
  }
  region.min = region.min.cwiseMax(grid.bounds().min);
  region.max = region.max.cwiseMin(grid.bounds().max);
  CollisionChecker checker(grid, collision_);
  checker.prepare({region.min - core::Vec3::Constant(1.0), region.max + core::Vec3::Constant(1.0)}, robot);

  // G_H: grown from the robot over the region; viewpoints join it or are discarded.
  Graph g;
  const int root = g.addVertex(robot);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto extend = [&](const core::Vec3& target) -> int {
    // Connect `target` to the nearest graph vertices it sees within edge_max.
    for (int w : g.near(target, params_.edge_max)) {
      if (checker.segmentFree(g.position(w), target)) {
        const int v = g.addVertex(target);
        g.addEdge(v, w);
        return v;
      }
    }
    return -1;
  };
  for (int attempt = 0; attempt < 20 * params_.graph_vertices && g.size() < params_.graph_vertices; ++attempt) {
    core::Vec3 p = region.min + (region.max - region.min).cwiseProduct(core::Vec3(u01(rng_), u01(rng_), u01(rng_)));
    const int n = g.nearest(p);
    const core::Vec3 d = p - g.position(n);
    if (d.norm() > params_.edge_max) p = g.position(n) + d * (params_.edge_max / d.norm());
    if ((p - g.position(n)).norm() < 0.3 || !checker.pointFree(p) || !checker.segmentFree(g.position(n), p)) continue;
    const int v = g.addVertex(p);
    g.addEdge(n, v);
    for (int w : g.near(p, params_.edge_max))
      if (w != v && w != n && checker.segmentFree(p, g.position(w))) g.addEdge(v, w);
  }

  auto seesEdge = [&](const core::Vec3& p, size_t e) {
    const core::Vec3 m = midpoint(e);
    const core::Vec3 d = m - p;
    const double dist = d.norm();
    if (dist > params_.d_v_max || dist < 1e-6) return false;
    if (std::abs(std::asin(std::clamp(d.z() / dist, -1.0, 1.0))) > params_.sensor_vfov / 2) return false;
    if (holeViewingAngle(semantic, semantic.hole_edges[e], p) >= params_.theta_h_max) return false;
    return !occluded(grid, p, m, 0.3);
  };

  // W_c: per edge, the admissible sample with the lowest theta_v.
  struct Candidate {
    int vertex;
    size_t edge;
  };
  std::vector<Candidate> candidates;
  for (size_t e : edges) {
    const core::Vec3 m = midpoint(e);
    int best = -1;
    double best_theta = params_.theta_h_max;
    for (int s = 0; s < params_.samples_per_edge; ++s) {
      const double r = params_.d_v_min + u01(rng_) * (params_.d_v_max - params_.d_v_min);
      const double az = 2 * M_PI * u01(rng_);
      const double el = (u01(rng_) * 2 - 1) * params_.sensor_vfov / 2;
      const core::Vec3 p = m + r * core::Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      if (!grid.inside(p) || !checker.pointFree(p)) continue;
      const double theta = holeViewingAngle(semantic, semantic.hole_edges[e], p);
      if (theta >= best_theta || !seesEdge(p, e)) continue;
      const int v = extend(p);
      if (v < 0) continue;
      best = v;
      best_theta = theta;
    }
    if (best >= 0) candidates.push_back({best, e});
  }
  result.edges_with_viewpoint = candidates.size();
  if (candidates.empty()) return done(PlanOutcome::kNoGain, "no admissible viewpoint for any boundary edge");

  // W_s: greedy reduction; each selected viewpoint serves every edge it sees within the angle.
  const auto sp = dijkstra(g, root);
  std::vector<uint8_t> served(semantic.hole_edges.size(), 0);
  struct Selected {
    int vertex;
    size_t serves;
  };
  std::vector<Selected> selected;
  std::vector<Candidate> remaining = candidates;
  while (!remaining.empty()) {
    // Pick the candidate that serves most still-unserved edges.
    size_t best_i = 0, best_count = 0;
    for (size_t i = 0; i < remaining.size(); ++i) {
      size_t count = 0;
      for (size_t e : edges) count += !served[e] && seesEdge(g.position(remaining[i].vertex), e);
      if (count > best_count) {
        best_count = count;
        best_i = i;
      }
    }
    if (best_count == 0) break;
    const int v = remaining[best_i].vertex;
    for (size_t e : edges)
      if (!served[e] && seesEdge(g.position(v), e)) served[e] = 1;
    selected.push_back({v, best_count});
    std::vector<Candidate> next;
    for (const auto& c : remaining)
      if (!served[c.edge]) next.push_back(c);
    remaining.swap(next);
  }
  result.selected_viewpoints = selected.size();
  if (selected.empty()) return done(PlanOutcome::kNoGain, "no admissible viewpoint for any boundary edge");

  // Fly to the closest selected viewpoint along G_H.
  int target = -1;
  for (const auto& s : selected)
    if (sp.reachable(s.vertex) && (target < 0 || sp.distance[s.vertex] < sp.distance[target])) target = s.vertex;
  if (target < 0) return done(PlanOutcome::kNoPath, "selected viewpoints are not reachable");
  for (const auto& s : selected)
    if (s.vertex == target) result.edges_served = s.serves;
  PlannedPath path;
  for (int v : sp.pathTo(target)) path.points.push_back(g.position(v));
  path.yaws.assign(path.points.size(), robot_yaw);
  for (size_t i = 1; i < path.points.size(); ++i) {
    const core::Vec3 d = path.points[i] - path.points[i - 1];
    path.yaws[i] = d.head<2>().norm() > 1e-6 ? std::atan2(d.y(), d.x()) : path.yaws[i - 1];
  }
  result.viewpoint = g.position(target);
  result.path = std::move(path);
  result.cost_s = sp.distance[target] / params_.speed;
  return done(PlanOutcome::kFound, "");
}

}  // namespace swap::planner
