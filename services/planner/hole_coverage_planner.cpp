#include "planner/hole_coverage_planner.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "core/params.hpp"
#include "planner/camera_model.hpp"

namespace swap::planner {

void HoleCoverageParams::validate() const {
  // theta_h_max is read in degrees (theta_h_max_deg). sensor, edge_max and speed are the gain's
  // and the exploration's, read and checked there: they go by their field names.
  core::ParamCheck()
      .range("d_v_max", d_v_max, {0.1, 100})
      .range("d_v_min", d_v_min, {0.05, 100})
      .rule("d_v_max", d_v_max > d_v_min, "must be > d_v_min")
      .range("theta_h_max_deg", core::radToDeg(theta_h_max), {1, 180})
      .above("sensor", sensor.vfov, 0, M_PI)
      .range("samples_per_edge", samples_per_edge, {1, 10000})
      .range("max_edges", max_edges, {1, 100000})
      .range("graph_vertices", graph_vertices, {2, 100000})
      .above("edge_max", edge_max, 0)
      .above("speed", speed, 0)
      .done();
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

namespace {

struct Candidate {
  int vertex;
  size_t edge;
};

struct Selected {
  int vertex;
  size_t serves;
};

// Edges to serve this step, evenly spread when there are many.
std::vector<size_t> spreadEdges(size_t count, int max_edges) {
  std::vector<size_t> edges;
  const size_t stride = std::max<size_t>(1, count / max_edges);
  for (size_t i = 0; i < count; i += stride) edges.push_back(i);
  return edges;
}

core::Vec3 edgeMidpoint(const SemanticModel& semantic, size_t e) {
  const auto& be = semantic.hole_edges[e];
  return core::Vec3(0.5 * (semantic.vertices[be.v0] + semantic.vertices[be.v1]));
}

// Where the edges' viewpoints may lie (within d_v_max of a midpoint), with the robot, in the grid.
core::Aabb viewpointRegion(const OccupancyGrid& grid, const SemanticModel& semantic, const std::vector<size_t>& edges,
                           const core::Vec3& robot, double d_v_max) {
  core::Aabb region{robot, robot};
  for (size_t e : edges) {
    region.min = region.min.cwiseMin(edgeMidpoint(semantic, e) - core::Vec3::Constant(d_v_max));
    region.max = region.max.cwiseMax(edgeMidpoint(semantic, e) + core::Vec3::Constant(d_v_max));
  }
  region.min = region.min.cwiseMax(grid.bounds().min);
  region.max = region.max.cwiseMin(grid.bounds().max);
  return region;
}

// Random samples over the region, each joined to its nearest vertex and the free ones around it.
void growGraph(Graph& g, const CollisionChecker& checker, const core::Aabb& region, const HoleCoverageParams& params,
               std::mt19937_64& rng, std::uniform_real_distribution<double>& u01) {
  for (int attempt = 0; attempt < 20 * params.graph_vertices && g.size() < params.graph_vertices; ++attempt) {
    core::Vec3 p = region.min + (region.max - region.min).cwiseProduct(core::Vec3(u01(rng), u01(rng), u01(rng)));
    const int n = g.nearest(p);
    const core::Vec3 d = p - g.position(n);
    if (d.norm() > params.edge_max) p = g.position(n) + d * (params.edge_max / d.norm());
    if ((p - g.position(n)).norm() < 0.3 || !checker.pointFree(p) || !checker.segmentFree(g.position(n), p)) continue;
    const int v = g.addVertex(p);
    g.addEdge(n, v);
    for (int w : g.near(p, params.edge_max))
      if (w != v && w != n && checker.segmentFree(p, g.position(w))) g.addEdge(v, w);
  }
}

// Connects `target` to the nearest graph vertices it sees within edge_max: its vertex, or -1.
int joinGraph(Graph& g, const CollisionChecker& checker, const core::Vec3& target, double edge_max) {
  for (int w : g.near(target, edge_max)) {
    if (checker.segmentFree(g.position(w), target)) {
      const int v = g.addVertex(target);
      g.addEdge(v, w);
      return v;
    }
  }
  return -1;
}

// Whether a viewpoint at `p` serves edge `e`: near enough, in the sensor's vertical field of view,
// under theta_H_max and unoccluded.
bool seesEdge(const OccupancyGrid& grid, const SemanticModel& semantic, const HoleCoverageParams& params,
              const core::Vec3& p, size_t e) {
  const core::Vec3 m = edgeMidpoint(semantic, e);
  const core::Vec3 d = m - p;
  const double dist = d.norm();
  if (dist > params.d_v_max || dist < 1e-6) return false;
  // Within the sensor's elevations (its azimuth: the viewpoint is yawed to face the edge).
  const double elevation = std::asin(std::clamp(d.z() / dist, -1.0, 1.0));
  if (std::abs(elevation - params.sensor.elevation) > params.sensor.vfov / 2) return false;
  if (holeViewingAngle(semantic, semantic.hole_edges[e], p) >= params.theta_h_max) return false;
  return !occluded(grid, p, m, 0.3);
}

// W_c: per edge, the admissible sample with the lowest theta_v (joined to `g`).
std::vector<Candidate> sampleViewpoints(const OccupancyGrid& grid, const SemanticModel& semantic,
                                        const HoleCoverageParams& params, const CollisionChecker& checker,
                                        const std::vector<size_t>& edges, Graph& g, std::mt19937_64& rng,
                                        std::uniform_real_distribution<double>& u01) {
  std::vector<Candidate> candidates;
  for (size_t e : edges) {
    const core::Vec3 m = edgeMidpoint(semantic, e);
    int best = -1;
    double best_theta = params.theta_h_max;
    for (int s = 0; s < params.samples_per_edge; ++s) {
      const double r = params.d_v_min + u01(rng) * (params.d_v_max - params.d_v_min);
      const double az = 2 * M_PI * u01(rng);
      // The edge seen from p at elevation -el: within the sensor's elevations.
      const double el = -params.sensor.elevation + (u01(rng) * 2 - 1) * params.sensor.vfov / 2;
      const core::Vec3 p = m + r * core::Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      if (!grid.inside(p) || !checker.pointFree(p)) continue;
      const double theta = holeViewingAngle(semantic, semantic.hole_edges[e], p);
      if (theta >= best_theta || !seesEdge(grid, semantic, params, p, e)) continue;
      const int v = joinGraph(g, checker, p, params.edge_max);
      if (v < 0) continue;
      best = v;
      best_theta = theta;
    }
    if (best >= 0) candidates.push_back({best, e});
  }
  return candidates;
}

// W_s: greedy reduction; each selected viewpoint serves every edge it sees within the angle.
std::vector<Selected> selectViewpoints(const OccupancyGrid& grid, const SemanticModel& semantic,
                                       const HoleCoverageParams& params, const Graph& g,
                                       const std::vector<size_t>& edges, const std::vector<Candidate>& candidates) {
  std::vector<uint8_t> served(semantic.hole_edges.size(), 0);
  std::vector<Selected> selected;
  std::vector<Candidate> remaining = candidates;
  while (!remaining.empty()) {
    // Pick the candidate that serves most still-unserved edges.
    size_t best_i = 0, best_count = 0;
    for (size_t i = 0; i < remaining.size(); ++i) {
      size_t count = 0;
      const core::Vec3& p = g.position(remaining[i].vertex);
      for (size_t e : edges) count += !served[e] && seesEdge(grid, semantic, params, p, e);
      if (count > best_count) {
        best_count = count;
        best_i = i;
      }
    }
    if (best_count == 0) break;
    const int v = remaining[best_i].vertex;
    for (size_t e : edges)
      if (!served[e] && seesEdge(grid, semantic, params, g.position(v), e)) served[e] = 1;
    selected.push_back({v, best_count});
    std::vector<Candidate> next;
    for (const auto& c : remaining)
      if (!served[c.edge]) next.push_back(c);
    remaining.swap(next);
  }
  return selected;
}

// The path along G_H to `target`, each point yawed along the leg that reaches it (the start keeps
// the robot's yaw, a vertical leg the yaw before).
PlannedPath pathAlongGraph(const Graph& g, const ShortestPaths& sp, int target, double robot_yaw) {
  PlannedPath path;
  for (int v : sp.pathTo(target)) path.points.push_back(g.position(v));
  path.yaws.assign(path.points.size(), robot_yaw);
  for (size_t i = 1; i < path.points.size(); ++i) {
    const core::Vec3 d = path.points[i] - path.points[i - 1];
    path.yaws[i] = d.head<2>().norm() > 1e-6 ? std::atan2(d.y(), d.x()) : path.yaws[i - 1];
  }
  return path;
}

}  // namespace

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

  const std::vector<size_t> edges = spreadEdges(semantic.hole_edges.size(), params_.max_edges);
  result.boundary_edges = semantic.hole_edges.size();
  const core::Aabb region = viewpointRegion(grid, semantic, edges, robot, params_.d_v_max);
  CollisionChecker checker(grid, collision_);
  checker.prepare({region.min - core::Vec3::Constant(1.0), region.max + core::Vec3::Constant(1.0)}, robot);

  // G_H: grown from the robot over the region; viewpoints join it or are discarded.
  Graph g;
  const int root = g.addVertex(robot);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  growGraph(g, checker, region, params_, rng_, u01);

  const std::vector<Candidate> candidates = sampleViewpoints(grid, semantic, params_, checker, edges, g, rng_, u01);
  result.edges_with_viewpoint = candidates.size();
  if (candidates.empty()) return done(PlanOutcome::kNoGain, "no admissible viewpoint for any boundary edge");

  const auto sp = dijkstra(g, root);
  const std::vector<Selected> selected = selectViewpoints(grid, semantic, params_, g, edges, candidates);
  result.selected_viewpoints = selected.size();
  if (selected.empty()) return done(PlanOutcome::kNoGain, "no admissible viewpoint for any boundary edge");

  // Fly to the closest selected viewpoint along G_H.
  int target = -1;
  for (const auto& s : selected)
    if (sp.reachable(s.vertex) && (target < 0 || sp.distance[s.vertex] < sp.distance[target])) target = s.vertex;
  if (target < 0) return done(PlanOutcome::kNoPath, "selected viewpoints are not reachable");
  for (const auto& s : selected)
    if (s.vertex == target) result.edges_served = s.serves;
  PlannedPath path = pathAlongGraph(g, sp, target, robot_yaw);
  if (!params_.sensor.allAround()) {
    // A sensor that does not see all around faces the edge it was chosen for at the viewpoint.
    for (const auto& c : candidates)
      if (c.vertex == target) {
        const auto& e = semantic.hole_edges[c.edge];
        const core::Vec3 d = 0.5 * (semantic.vertices[e.v0] + semantic.vertices[e.v1]) - g.position(target);
        if (d.head<2>().norm() > 1e-6) path.yaws.back() = std::atan2(d.y(), d.x());
        break;
      }
  }
  result.viewpoint = g.position(target);
  result.path = std::move(path);
  result.cost_s = sp.distance[target] / params_.speed;
  return done(PlanOutcome::kFound, "");
}

}  // namespace swap::planner
