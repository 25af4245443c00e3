#include "planner/exploration_planner.hpp"

#include "core/params.hpp"
#include "planner/point_to_point.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <stdexcept>

namespace swap::planner {

namespace {

double headingOf(const core::Vec3& d, double fallback) {
  return d.head<2>().norm() > 1e-6 ? std::atan2(d.y(), d.x()) : fallback;
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

void ExplorationParams::validate() const {
  core::ParamCheck check;
  for (int a = 0; a < 3; ++a) check.range("local_half_extent", local_half_extent[a], {0.5, 100});
  check.range("max_vertices", max_vertices, {2, 5000})
      .range("max_samples", max_samples, {2, 100000})
      .rule("max_samples", max_samples >= max_vertices, "must be >= max_vertices")
      .range("edge_min", edge_min, {0.05, 10})
      .range("edge_max", edge_max, {0.1, 20})
      .rule("edge_max", edge_max > edge_min, "must be > edge_min")
      .range("max_neighbours", max_neighbours, {0, 100})
      .range("lambda_length", lambda_length, {0, 10})
      .range("lambda_direction", lambda_direction, {0, 10})
      .range("min_local_gain_m3", min_local_gain_m3, {0, 1e6})
      .range("frontier_gain_m3", frontier_gain_m3, {0, 1e6})
      .range("min_local_gain_m2", min_local_gain_m2, {0, 1e6})
      .range("frontier_gain_m2", frontier_gain_m2, {0, 1e6})
      .range("frontier_spacing", frontier_spacing, {0, 100})
      .range("lambda_global", lambda_global, {0, 10})
      .range("max_local_path", max_local_path, {0.1, 1000})
      .range("speed", speed, {0.05, 20})
      .range("homing_speed", homing_speed, {0.05, 20})
      .range("home_reserve_s", home_reserve_s, {0, 1e5})
      .done();
}

ExplorationPlanner::ExplorationPlanner(const ExplorationParams& params, const CollisionParams& collision,
                                       const GainParams& gain, GainKind kind)
    : params_(params), collision_params_(collision), gain_params_(gain), kind_(kind), rng_(params.seed) {
  params.validate();
  collision.validate();
  gain.validate();
}

ExplorationPlanner::~ExplorationPlanner() = default;

void ExplorationPlanner::ensureEvaluator(const OccupancyGrid& grid) {
  if (evaluator_grid_ != &grid) {
    evaluator_ = std::make_unique<GainEvaluator>(grid, gain_params_);
    evaluator_grid_ = &grid;
  }
}

PlannedPath ExplorationPlanner::pathAlong(const Graph& g, const std::vector<int>& vertices) const {
  PlannedPath path;
  for (int v : vertices) path.points.push_back(g.position(v));
  return path;
}

PlannedPath ExplorationPlanner::shortcut(const PlannedPath& path, const CollisionChecker& checker) const {
  // Greedy shortcutting: from each kept point jump to the farthest point still visible.
  if (path.points.size() <= 2) return path;
  PlannedPath out;
  size_t i = 0;
  out.points.push_back(path.points.front());
  while (i + 1 < path.points.size()) {
    size_t j = path.points.size() - 1;
    while (j > i + 1 && !checker.segmentFree(path.points[i], path.points[j])) --j;
    out.points.push_back(path.points[j]);
    i = j;
  }
  return out;
}

namespace {

PlannedPath withYaws(PlannedPath path, double start_yaw) {
  path.yaws.assign(path.points.size(), start_yaw);
  for (size_t i = 1; i < path.points.size(); ++i)
    path.yaws[i] = headingOf(path.points[i] - path.points[i - 1], path.yaws[i - 1]);
  return path;
}

PlannedPath truncate(const PlannedPath& path, double max_length) {
  PlannedPath out;
  if (path.points.empty()) return out;
  out.points.push_back(path.points.front());
  double left = max_length;
  for (size_t i = 1; i < path.points.size() && left > 1e-6; ++i) {
    const core::Vec3 d = path.points[i] - path.points[i - 1];
    const double l = d.norm();
    if (l <= left) {
      out.points.push_back(path.points[i]);
      left -= l;
    } else {
      out.points.push_back(path.points[i - 1] + d * (left / l));
      left = 0;
    }
  }
  return out;
}

constexpr int kLocalRoot = 0;  // the robot's vertex of the local graph (sampleLocalGraph)

// Whether any cell within 2 m of `p` is mapped free.
bool freeSpaceAround(const OccupancyGrid& grid, const core::Vec3& p) {
  const Index c = grid.indexOf(p);
  const int r = std::max(1, static_cast<int>(std::ceil(2.0 / grid.resolution())));
  bool any_free = false;
  for (int z = c.z - r; z <= c.z + r && !any_free; ++z)
    for (int y = c.y - r; y <= c.y + r && !any_free; ++y)
      for (int x = c.x - r; x <= c.x + r && !any_free; ++x) any_free = grid.at(Index{x, y, z}) == Cell::kFree;
  return any_free;
}

}  // namespace

Graph sampleLocalGraph(const CollisionChecker& checker, const core::Vec3& root, const core::Aabb& bounds,
                       const ExplorationParams& params, std::mt19937_64& rng) {
  Graph local;
  local.addVertex(root);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int attempt = 0; attempt < params.max_samples && local.size() < params.max_vertices; ++attempt) {
    core::Vec3 p = root + core::Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(params.local_half_extent);
    p = p.cwiseMax(bounds.min).cwiseMin(bounds.max);
    const int n = local.nearest(p);
    core::Vec3 d = p - local.position(n);
    const double dist = d.norm();
    if (dist < params.edge_min) continue;
    if (dist > params.edge_max) p = local.position(n) + d * (params.edge_max / dist);
    if (!checker.pointFree(p) || !checker.segmentFree(local.position(n), p)) continue;
    const int v = local.addVertex(p);
    local.addEdge(n, v);
    int extra = 0;
    for (int u : local.near(p, params.edge_max)) {
      if (u == v || u == n) continue;
      if (checker.segmentFree(local.position(u), p)) {
        local.addEdge(u, v);
        if (++extra >= params.max_neighbours) break;
      }
    }
  }
  return local;
}

int ExplorationPlanner::connectToGlobal(const core::Vec3& p, const CollisionChecker& checker) {
  for (int v : global_.near(p, 0.3)) return v;  // already there
  const int id = global_.addVertex(p);
  int connected = 0;
  for (int u : global_.near(p, 3.0 * params_.edge_max)) {
    if (u == id) continue;
    if (checker.segmentFree(p, global_.position(u))) {
      global_.addEdge(id, u);
      if (++connected >= params_.max_neighbours) break;
    }
  }
  return id;
}

void ExplorationPlanner::addTraversedPath(const OccupancyGrid& grid, const std::vector<core::Vec3>& points) {
  if (points.empty()) return;
  CollisionChecker checker(grid, collision_params_);
  core::Aabb region{points.front(), points.front()};
  for (const auto& p : points) {
    region.min = region.min.cwiseMin(p);
    region.max = region.max.cwiseMax(p);
  }
  const core::Vec3 margin = core::Vec3::Constant(3.0 * params_.edge_max);
  checker.prepare({region.min - margin, region.max + margin}, points.front());
  if (home_ < 0) home_ = global_.addVertex(points.front());
  int previous = connectToGlobal(points.front(), checker);
  for (size_t i = 1; i < points.size(); ++i) {
    // Each point also joins the graph around it: a long tour kept as a bare chain would make the
    // way home from its far end run back along the whole tour.
    const auto close = global_.near(points[i], 0.3);
    int v = -1;
    // The graph is kept: it links no blocked vertex (a blocked robot's start) but by the flown edge.
    for (int u : close)
      if (checker.pointFree(global_.position(u)) &&
          checker.segmentFree(global_.position(previous), global_.position(u)))
        v = u;
    if (v < 0) {
      v = global_.addVertex(points[i]);
      int links = 0;
      for (int u : global_.near(points[i], params_.edge_max)) {
        if (u == v || u == previous || links >= 3) continue;
        if (checker.pointFree(global_.position(u)) && checker.segmentFree(points[i], global_.position(u))) {
          global_.addEdge(v, u);
          ++links;
        }
      }
    }
    if (v != previous) global_.addEdge(previous, v);  // the planner checked this segment (or it was just checked)
    previous = v;
  }
  connectToGlobal(points.back(), checker);
}

double ExplorationPlanner::gainMeasure(double cells, const OccupancyGrid& grid) const {
  const double r = grid.resolution();
  return cells * (kind_ == GainKind::kSurface ? r * r : grid.cellVolume());
}
double ExplorationPlanner::minLocalGain() const {
  return kind_ == GainKind::kSurface ? params_.min_local_gain_m2 : params_.min_local_gain_m3;
}
double ExplorationPlanner::frontierGain() const {
  return kind_ == GainKind::kSurface ? params_.frontier_gain_m2 : params_.frontier_gain_m3;
}

double ExplorationPlanner::timeToHome(const core::Vec3& p) const { return timeToHome(std::vector<core::Vec3>{p}); }

double ExplorationPlanner::timeToHome(const std::vector<core::Vec3>& points) const {
  if (home_ < 0) return 0.0;
  // From home over the graph, entered at the best of the vertices around each point: the nearest
  // one alone may sit on a branch that reaches home only the long way round.
  const auto sp = dijkstra(global_, home_);
  double worst = 0.0;
  for (const auto& p : points) {
    double along = std::numeric_limits<double>::infinity();
    auto consider = [&](int v) {
      if (sp.reachable(v)) along = std::min(along, sp.distance[v] + (global_.position(v) - p).norm());
    };
    for (int v : global_.near(p, params_.edge_max)) consider(v);
    if (!std::isfinite(along)) consider(global_.nearest(p));
    if (!std::isfinite(along)) along = (global_.position(home_) - p).norm();
    worst = std::max(worst, along);
  }
  return worst / params_.homing_speed;
}

// Per vertex of the local graph, in vertex order.
struct ExplorationPlanner::LocalScores {
  std::vector<double> score;        // the path's discounted gain, penalised by turning away
  std::vector<double> accumulated;  // the path's discounted gain
  std::vector<int> order;           // vertices by distance from the robot
};

ExplorationResult ExplorationPlanner::plan(const OccupancyGrid& grid, const ExplorationRequest& request,
                                           const FclValidator* validator) {
  const auto start = std::chrono::steady_clock::now();
  ExplorationResult result;
  ensureEvaluator(grid);
  const core::Vec3 root_p = request.position;
  if (!root_p.allFinite() || !grid.inside(root_p)) {
    result.outcome = PlanOutcome::kNoPath;
    result.reason = "robot position is outside the exploration bounds";
    return result;
  }

  // An empty map (the mapper has only just started) says nothing about what is left to explore.
  if (!freeSpaceAround(grid, root_p)) {
    result.outcome = PlanOutcome::kMapNotReady;
    result.reason = "no free space mapped around the robot yet";
    result.compute_s = seconds(start);
    return result;
  }

  CollisionChecker checker(grid, collision_params_);
  const core::Vec3 margin = core::Vec3::Constant(params_.edge_max);
  checker.prepare({root_p - params_.local_half_extent - margin, root_p + params_.local_half_extent + margin}, root_p);

  if (home_ < 0) home_ = request.home ? connectToGlobal(*request.home, checker) : global_.addVertex(root_p);
  const int global_root = connectToGlobal(root_p, checker);

  // Return home when the budget calls for it.
  if (request.time_left_s <= timeToHome(root_p) + params_.home_reserve_s) {
    auto home = planHome(grid, request);
    home.compute_s = seconds(start);
    return home;
  }

  // Local graph: RRG in the local box.
  const Graph local = sampleLocalGraph(checker, root_p, grid.bounds(), params_, rng_);
  result.local_vertices = local.size();
  if (local.size() < 2 && tryTurnInPlace(grid, request, result)) {
    result.compute_s = seconds(start);
    return result;
  }
  if (local.size() < 2 && frontiers_.empty()) {
    result.outcome = PlanOutcome::kNoPath;
    result.reason = "no collision-free vertex could be sampled around the robot";
    result.compute_s = seconds(start);
    return result;
  }
  const auto sp = dijkstra(local, kLocalRoot);
  const auto gains = localGains(local, sp, request.yaw);
  const LocalScores scores = scoreLocalPaths(local, sp, gains, root_p, request.yaw);
  rememberFrontiers(grid, local, sp, gains, scores.order, global_root);
  if (tryLocalTargets(grid, request, validator, local, sp, scores, global_root, result) ||
      tryTurnInPlace(grid, request, result)) {
    result.compute_s = seconds(start);
    result.local_vertices = local.size();
    return result;
  }
  result = globalStage(grid, request, checker, global_root);
  result.local_vertices = local.size();
  result.compute_s = seconds(start);
  return result;
}

bool ExplorationPlanner::tryTurnInPlace(const OccupancyGrid& grid, const ExplorationRequest& request,
                                        ExplorationResult& result) {
  // The range sensor's (volumetric) gain only: the surface-gain baseline stays the paper's.
  const Frustum& sensor = gain_params_.depth_sensor;
  if (kind_ != GainKind::kVolumetric || sensor.allAround() || !std::isfinite(request.yaw)) return false;
  // Yaws a quarter of the field of view apart, beyond the one it already looks along.
  const int n = std::max(4, static_cast<int>(std::ceil(2 * M_PI / (sensor.hfov / 4))));
  std::vector<core::Vec3> positions(size_t(n - 1), request.position);
  std::vector<double> yaws;
  for (int k = 1; k < n; ++k) yaws.push_back(core::wrapAngle(request.yaw + 2 * M_PI * k / n));
  const auto gains = evaluator_->evaluate(positions, yaws, kind_);
  const auto best = std::max_element(gains.begin(), gains.end()) - gains.begin();
  if (gainMeasure(gains[size_t(best)], grid) < minLocalGain()) return false;
  result.outcome = PlanOutcome::kFound;
  result.path.points = {request.position, request.position};
  result.path.yaws = {request.yaw, yaws[size_t(best)]};
  result.gain = gains[size_t(best)];
  constexpr double kTurnRate = M_PI / 3;  // [rad/s] a multirotor's usual yaw rate limit, for the cost alone
  result.cost_s = std::abs(core::wrapAngle(yaws[size_t(best)] - request.yaw)) / kTurnRate;
  result.frontiers = frontierCount();
  return true;
}

std::vector<double> ExplorationPlanner::localGains(const Graph& local, const ShortestPaths& sp, double yaw) {
  // Gain of every vertex, with the yaw it would be reached with.
  std::vector<core::Vec3> positions;
  std::vector<double> yaws;
  for (int v = 0; v < local.size(); ++v) {
    positions.push_back(local.position(v));
    const int parent = sp.parent[v];
    yaws.push_back(parent < 0 ? yaw : headingOf(local.position(v) - local.position(parent), yaw));
  }
  return evaluator_->evaluate(positions, yaws, kind_);
}

ExplorationPlanner::LocalScores ExplorationPlanner::scoreLocalPaths(const Graph& local, const ShortestPaths& sp,
                                                                    const std::vector<double>& gains,
                                                                    const core::Vec3& root_p, double yaw) const {
  // Path score: discounted gains along the path, penalised by turning away from the heading.
  LocalScores s;
  s.score.assign(local.size(), 0.0);
  s.accumulated.assign(local.size(), 0.0);
  s.order.resize(local.size());
  for (int v = 0; v < local.size(); ++v) s.order[v] = v;
  std::sort(s.order.begin(), s.order.end(), [&](int a, int b) { return sp.distance[a] < sp.distance[b]; });
  for (int v : s.order) {
    if (!sp.reachable(v)) continue;
    const int parent = sp.parent[v];
    s.accumulated[v] =
        (parent < 0 ? 0.0 : s.accumulated[parent]) + gains[v] * std::exp(-params_.lambda_length * sp.distance[v]);
    const double heading_dev =
        v == kLocalRoot ? 0.0 : std::abs(core::wrapAngle(headingOf(local.position(v) - root_p, yaw) - yaw));
    s.score[v] = s.accumulated[v] * std::exp(-params_.lambda_direction * heading_dev);
  }
  return s;
}

void ExplorationPlanner::rememberFrontiers(const OccupancyGrid& grid, const Graph& local, const ShortestPaths& sp,
                                           const std::vector<double>& gains, const std::vector<int>& order,
                                           int global_root) {
  // Remember frontiers: vertices of useful gain, spaced apart, reachable through the global graph.
  std::vector<int> by_gain(order);
  std::sort(by_gain.begin(), by_gain.end(), [&](int a, int b) { return gains[a] > gains[b]; });
  for (int v : by_gain) {
    if (gainMeasure(gains[v], grid) < frontierGain()) break;
    if (!sp.reachable(v) || v == kLocalRoot) continue;
    bool near_existing = false;
    for (const auto& f : frontiers_)
      if ((global_.position(f.vertex) - local.position(v)).norm() < params_.frontier_spacing) near_existing = true;
    if (near_existing) continue;
    // Add the local path to the frontier into the global graph.
    int previous = global_root;
    for (int u : sp.pathTo(v)) {
      if (u == kLocalRoot) continue;
      const int g = global_.addVertex(local.position(u));
      global_.addEdge(previous, g);
      previous = g;
    }
    frontiers_.push_back({previous, gains[v]});
  }
}

bool ExplorationPlanner::tryLocalTargets(const OccupancyGrid& grid, const ExplorationRequest& request,
                                         const FclValidator* validator, const Graph& local, const ShortestPaths& sp,
                                         const LocalScores& scores, int global_root, ExplorationResult& result) {
  const auto& score = scores.score;
  const auto& accumulated = scores.accumulated;
  int best = -1;
  for (int v = 0; v < local.size(); ++v)
    if (v != kLocalRoot && sp.reachable(v) && (best < 0 || score[v] > score[best])) best = v;
  const bool local_gain_low = best < 0 || gainMeasure(accumulated[best], grid) < minLocalGain();
  if (local_gain_low) return false;
  // Try the best targets until one survives the exact check.
  std::vector<int> candidates;
  for (int v = 0; v < local.size(); ++v)
    if (v != kLocalRoot && sp.reachable(v)) candidates.push_back(v);
  std::sort(candidates.begin(), candidates.end(), [&](int a, int b) { return score[a] > score[b]; });
  for (size_t c = 0; c < std::min<size_t>(5, candidates.size()); ++c) {
    const int target = candidates[c];
    if (gainMeasure(accumulated[target], grid) < minLocalGain()) break;
    PlannedPath path = withYaws(truncate(pathAlong(local, sp.pathTo(target)), params_.max_local_path), request.yaw);
    if (validator && !validator->pathFree(path.points, collision_params_.step)) continue;
    result.outcome = PlanOutcome::kFound;
    result.path = path;
    result.gain = accumulated[target];
    result.cost_s = path.length() / params_.speed;
    // The flown path joins the global graph (it is known to be free).
    int previous = global_root;
    for (size_t i = 1; i < path.points.size(); ++i) {
      const int g = global_.addVertex(path.points[i]);
      global_.addEdge(previous, g);
      previous = g;
    }
    result.frontiers = frontierCount();
    return true;
  }
  return false;
}

ExplorationResult ExplorationPlanner::globalStage(const OccupancyGrid& grid, const ExplorationRequest& request,
                                                  CollisionChecker& checker, int root) {
  ExplorationResult result;
  result.global = true;
  // Refresh frontier gains: the map has grown since they were found.
  std::vector<core::Vec3> positions;
  std::vector<double> yaws;
  for (const auto& f : frontiers_) {
    positions.push_back(global_.position(f.vertex));
    yaws.push_back(request.yaw);
  }
  const auto gains = evaluator_->evaluate(positions, yaws, kind_);
  std::vector<Frontier> kept;
  for (size_t i = 0; i < frontiers_.size(); ++i)
    if (gainMeasure(gains[i], grid) >= frontierGain()) kept.push_back({frontiers_[i].vertex, gains[i]});
  frontiers_ = kept;
  result.frontiers = frontierCount();
  if (frontiers_.empty()) {
    result.outcome = PlanOutcome::kNoGain;
    result.reason = "no local gain and no frontier left: exploration complete";
    return result;
  }
  const auto sp = dijkstra(global_, root);
  int best = -1;
  double best_score = -1;
  for (size_t i = 0; i < frontiers_.size(); ++i) {
    const int v = frontiers_[i].vertex;
    if (!sp.reachable(v) || v == root) continue;
    const double s = frontiers_[i].gain * std::exp(-params_.lambda_global * sp.distance[v]);
    if (s > best_score) {
      best_score = s;
      best = static_cast<int>(i);
    }
  }
  if (best < 0) {
    // The graph does not connect: try OMPL point-to-point to the highest-gain frontiers.
    std::vector<size_t> by_gain(frontiers_.size());
    for (size_t i = 0; i < by_gain.size(); ++i) by_gain[i] = i;
    std::sort(by_gain.begin(), by_gain.end(), [&](size_t a, size_t b) { return frontiers_[a].gain > frontiers_[b].gain; });
    for (size_t k = 0; k < std::min<size_t>(3, by_gain.size()); ++k) {
      const core::Vec3 goal = global_.position(frontiers_[by_gain[k]].vertex);
      PointToPointParams pp;
      pp.seed = params_.seed + frontiers_.size();
      // From the robot's own pose (root may be a vertex near it): a blocked robot may leave it.
      const auto found = planPointToPoint(checker, grid.bounds(), request.position, goal, pp);
      if (!found) continue;
      PlannedPath path;
      path.points = *found;
      path = withYaws(path, request.yaw);
      addTraversedPath(grid, path.points);
      frontiers_.erase(frontiers_.begin() + static_cast<long>(by_gain[k]));
      result.outcome = PlanOutcome::kFound;
      result.path = path;
      result.cost_s = path.length() / params_.speed;
      result.frontiers = frontierCount();
      return result;
    }
    result.outcome = PlanOutcome::kNoPath;
    result.reason = std::to_string(frontiers_.size()) + " frontiers, none reachable along the global graph or by OMPL";
    return result;
  }
  const int target = frontiers_[best].vertex;
  PlannedPath path = withYaws(shortcut(pathAlong(global_, sp.pathTo(target)), checker), request.yaw);
  // The frontier will have been visited: drop it.
  frontiers_.erase(frontiers_.begin() + best);
  result.outcome = PlanOutcome::kFound;
  result.path = path;
  result.gain = gains.empty() ? 0 : best_score;
  result.cost_s = path.length() / params_.speed;
  result.frontiers = frontierCount();
  return result;
}

ExplorationResult ExplorationPlanner::planHome(const OccupancyGrid& grid, const ExplorationRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  ExplorationResult result;
  result.homing = true;
  CollisionChecker checker(grid, collision_params_);
  const core::Vec3 margin = core::Vec3::Constant(params_.edge_max);
  checker.prepare({request.position - params_.local_half_extent - margin,
                   request.position + params_.local_half_extent + margin},
                  request.position);
  if (home_ < 0 && request.home) home_ = connectToGlobal(*request.home, checker);
  if (home_ < 0) {
    result.outcome = PlanOutcome::kNoGain;
    result.reason = "already home: no global graph yet";
    return result;
  }
  const int root = connectToGlobal(request.position, checker);
  const auto sp = dijkstra(global_, root);
  if (!sp.reachable(home_)) {
    PointToPointParams pp;
    pp.time_budget_s = 0.5;
    if (const auto found = planPointToPoint(checker, grid.bounds(), request.position, global_.position(home_), pp)) {
      result.path.points = *found;
      result.path = withYaws(result.path, request.yaw);
      result.outcome = PlanOutcome::kFound;
      result.cost_s = result.path.length() / params_.homing_speed;
      result.compute_s = seconds(start);
      return result;
    }
    result.outcome = PlanOutcome::kNoPath;
    result.reason = "home is not reachable along the global graph or by OMPL";
    return result;
  }
  result.path = withYaws(shortcut(pathAlong(global_, sp.pathTo(home_)), checker), request.yaw);
  result.outcome = PlanOutcome::kFound;
  result.cost_s = result.path.length() / params_.homing_speed;
  result.compute_s = seconds(start);
  return result;
}

}  // namespace swap::planner
