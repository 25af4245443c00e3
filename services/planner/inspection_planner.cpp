#include "planner/inspection_planner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "core/params.hpp"
#include "planner/point_to_point.hpp"
#include "tsp/solver.hpp"

namespace swap::planner {

// Keys and units are the planner config's inspection section (rates and angles in degrees).
void InspectionParams::validate() const {
  core::ParamCheck()
      .range("candidate_tours", candidate_tours, {1, 1000})
      .range("top_share", top_share, {0.001, 1})
      .range("graph_vertices", graph_vertices, {2, 100000})
      .range("roadmap_density", roadmap_density, {0, 100})
      .range("max_roadmap_vertices", max_roadmap_vertices, {2, 1000000})
      .rule("max_roadmap_vertices", max_roadmap_vertices >= graph_vertices, "must be >= graph_vertices")
      .range("viewpoint_samples", viewpoint_samples, {1, 100000})
      .range("yaw_samples", yaw_samples, {1, 360})
      .range("tries_per_face", tries_per_face, {1, 1000})
      .range("candidate_rounds", candidate_rounds, {1, 10})
      .range("edge_max", edge_max, {0.1, 20})
      .range("box_margin", box_margin, {0, 50})
      .range("min_view_distance", min_view_distance, {0, 10})
      .rule("min_view_distance", min_view_distance < camera.l_max, "must be below l_max")
      .range("occlusion_end_margin", occlusion_end_margin, {0, 10})
      .above("speed", speed, 0, 100)
      .range("yaw_rate_dps", core::radToDeg(yaw_rate), {1, 1000})
      .range("tsp_time_ms", tsp_time_ms, {1, 60000})
      .range("min_tour_share", min_tour_share, {0, 0.99})
      .range("cover_share", cover_share, {0.01, 1})
      .range("acceleration_mps2", acceleration, {0.01, 100})
      .above("camera_hfov", camera.hfov, 0, 2 * M_PI)
      .above("camera_vfov", camera.vfov, 0, M_PI)
      .range("theta_i_max_deg", core::radToDeg(camera.theta_max), {1, 90})
      .range("l_max", camera.l_max, {0.05, 100})
      .done();
}

InspectionPlanner::InspectionPlanner(const InspectionParams& params, const CollisionParams& collision)
    : params_(params), collision_(collision), rng_(params.seed) {
  params.validate();
  collision.validate();
}

namespace {

struct Viewpoint {
  int vertex;  ///< in G_I
  double yaw;
  double pitch;                 ///< camera elevation (0 without a gimbal)
  std::vector<uint32_t> faces;  ///< L_i
};

constexpr double kWidestShare = 0.75;  // share of face-directed samples near the widest view
constexpr double kWidestCone = 0.3;    // their share of tan(theta_max) off the normal

double headingTo(const core::Vec3& from, const core::Vec3& to) {
  return std::atan2(to.y() - from.y(), to.x() - from.x());
}
double elevationTo(const core::Vec3& from, const core::Vec3& to) {
  const core::Vec3 d = to - from;
  return std::atan2(d.z(), std::hypot(d.x(), d.y()));
}

/// What a residual sweep changes: the few faces left get many more, wider samples, and any of
/// them is worth flying to (the mission has nothing else left to do).
struct Search {
  int viewpoint_samples;
  int tries_per_face;
  double min_view_distance;
  double cone;  ///< share of tan(theta_max) the view directions span
  double min_tour_share;
  double cover_share;
};

Search searchFor(const InspectionParams& p, int effort) {
  const int e = std::clamp(effort, 0, 3);
  return {p.viewpoint_samples * (1 + 2 * e),
          p.tries_per_face * (1 + 3 * e),
          e > 0 ? 0.5 * p.min_view_distance : p.min_view_distance,
          e > 0 ? 1.0 : 0.8,
          e > 0 ? 0.0 : p.min_tour_share,
          e > 0 ? 1.0 : p.cover_share};
}

/// The semantic's box grown by l_max and a margin, within the map. The robot may be far from it.
core::Aabb inspectionRegion(const SemanticModel& semantic, const InspectionParams& p, const OccupancyGrid& grid) {
  const core::Vec3 inf = core::Vec3::Constant(std::numeric_limits<double>::infinity());
  core::Aabb region{inf, -inf};
  const double grow = p.camera.l_max + p.box_margin;
  for (int corner = 0; corner < 8; ++corner) {
    const core::Vec3 local((corner & 1 ? 1 : -1) * (semantic.box_half_extent.x() + grow),
                           (corner & 2 ? 1 : -1) * (semantic.box_half_extent.y() + grow),
                           (corner & 4 ? 1 : -1) * (semantic.box_half_extent.z() + grow));
    const core::Vec3 w = semantic.box_pose.position + semantic.box_pose.orientation * local;
    region.min = region.min.cwiseMin(w);
    region.max = region.max.cwiseMax(w);
  }
  region.min = region.min.cwiseMax(grid.bounds().min);
  region.max = region.max.cwiseMin(grid.bounds().max);
  return region;
}

/// Faces to inspect, bucketed by centroid in cells of l_max: a viewpoint only looks at the 27
/// cells around it instead of every face of the mesh.
class FaceBuckets {
 public:
  FaceBuckets(const SemanticModel& semantic, const std::vector<uint32_t>& faces, const InspectionParams& p,
              const OccupancyGrid& grid)
      : semantic_(semantic), params_(p), grid_(grid), cell_(p.camera.l_max) {
    for (uint32_t f : faces) buckets_[cellOf(semantic.centroid(f))].push_back(f);
  }
  /// L_i: the faces a view from `p` with `yaw` and `pitch` inspects.
  std::vector<uint32_t> visible(const core::Vec3& p, double yaw, double pitch) const {
    std::vector<uint32_t> seen;
    const auto c0 = cellOf(p);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = buckets_.find({c0[0] + dx, c0[1] + dy, c0[2] + dz});
          if (it == buckets_.end()) continue;
          for (uint32_t f : it->second) {
            const core::Vec3 c = semantic_.centroid(f);
            if (params_.camera.sees(p, yaw, pitch, c, semantic_.normal(f)) &&
                !occluded(grid_, p, c, params_.occlusion_end_margin))
              seen.push_back(f);
          }
        }
    return seen;
  }

 private:
  std::array<long, 3> cellOf(const core::Vec3& p) const {
    return {static_cast<long>(std::floor(p.x() / cell_)), static_cast<long>(std::floor(p.y() / cell_)),
            static_cast<long>(std::floor(p.z() / cell_))};
  }
  const SemanticModel& semantic_;
  const InspectionParams& params_;
  const OccupancyGrid& grid_;
  double cell_;
  std::map<std::array<long, 3>, std::vector<uint32_t>> buckets_;
};

/// One randomised greedy cover (pick among the top eta % by new faces) with redundant picks dropped.
struct Cover {
  std::vector<int> picks;  ///< into the reachable viewpoints
  size_t covered = 0;      ///< faces
};

}  // namespace

/// One inspection plan's working state: G_I, its viewpoints and the stages that build them.
struct InspectionPlanner::Plan {
  Plan(InspectionPlanner& planner, const OccupancyGrid& grid, const SemanticModel& semantic, const core::Vec3& robot,
       double robot_yaw, const Search& search)
      : params(planner.params_),
        rng(planner.rng_),
        grid(grid),
        semantic(semantic),
        robot(robot),
        robot_yaw(robot_yaw),
        search(search),
        checker(grid, planner.collision_) {}

  void prepare(const core::Aabb& r) {
    region = r;
    checker.prepare({region.min.cwiseMin(robot) - core::Vec3::Constant(1.0),
                     region.max.cwiseMax(robot) + core::Vec3::Constant(1.0)},
                    robot);
    root = g.addVertex(robot);
  }
  int connect(int v, int max_links);
  bool join(int from, int target, const core::Aabb& search_box, double budget_s, uint64_t seed);
  bool joinRobot(int target, const core::Aabb& search_box, double budget_s, uint64_t seed) {
    return join(root, target, search_box, budget_s, seed);
  }
  bool joinViewpoint(int v);
  void sampleRoadmap();
  void joinRobotToRoadmap();
  void uniformViewpoints(const FaceBuckets& faces, int uniform_count);
  void faceDirectedViewpoints(const FaceBuckets& faces, const std::vector<uint32_t>& pending,
                              std::chrono::steady_clock::time_point deadline);
  void systematicViewpoints(const FaceBuckets& faces, const std::vector<uint32_t>& pending,
                            std::chrono::steady_clock::time_point deadline);
  std::vector<Viewpoint> reachableViewpoints();
  Cover randomCover(const std::vector<Viewpoint>& reachable, double coverable_area);
  double tourCost(const std::vector<Viewpoint>& reachable, const Cover& cover, uint64_t seed, std::vector<int>& order);
  PlannedPath pathThrough(const std::vector<Viewpoint>& reachable, const Cover& cover, const std::vector<int>& order,
                          std::vector<int>& viewpoint_indices);
  const ShortestPaths& pathsFrom(int v);
  double flightTime(double distance) const;
  /// Residual faces, the tour's worth, k covers and their tours, the path: the plan's result.
  void coverAndOrder(const std::vector<Viewpoint>& reachable, const std::vector<uint32_t>& pending,
                     std::chrono::steady_clock::time_point deadline, InspectionResult& result);

  const InspectionParams& params;
  std::mt19937_64& rng;
  const OccupancyGrid& grid;
  const SemanticModel& semantic;
  const core::Vec3 robot;
  const double robot_yaw;
  const Search search;
  CollisionChecker checker;
  core::Aabb region;
  Graph g;
  int root = 0;
  std::vector<Viewpoint> viewpoints;
  std::vector<ShortestPaths> paths_from;  // shortest paths from a vertex, computed lazily
  std::vector<uint8_t> have_paths;
  int joins_left = 0;  // OMPL joins of views off the roadmap this plan may still try
};

int InspectionPlanner::Plan::connect(int v, int max_links) {
  int links = 0;
  for (int w : g.near(g.position(v), params.edge_max)) {
    if (w == v) continue;
    if (checker.segmentFree(g.position(v), g.position(w))) {
      g.addEdge(v, w);
      if (++links >= max_links) break;
    }
  }
  return links;
}

// Joins vertex `from` to vertex `target` along an OMPL path searched in `search_box`.
bool InspectionPlanner::Plan::join(int from, int target, const core::Aabb& search_box, double budget_s, uint64_t seed) {
  PointToPointParams pp;
  pp.seed = seed;
  pp.time_budget_s = budget_s;
  const auto way = planPointToPoint(checker, search_box, g.position(from), g.position(target), pp);
  if (!way) return false;
  int previous = from;
  for (size_t i = 1; i + 1 < way->size(); ++i) {
    const int v = g.addVertex((*way)[i]);
    g.addEdge(previous, v);
    previous = v;
  }
  g.addEdge(previous, target);
  return true;
}

// G_I: a roadmap sampled over the region (PRM style: every free sample joins its free neighbours).
void InspectionPlanner::Plan::sampleRoadmap() {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const core::Vec3 extent = region.max - region.min;
  const int roadmap_size = std::clamp(static_cast<int>(params.roadmap_density * extent.prod()), params.graph_vertices,
                                      params.max_roadmap_vertices);
  for (int attempt = 0; attempt < 20 * roadmap_size && g.size() < roadmap_size; ++attempt) {
    const core::Vec3 p = region.min + (region.max - region.min).cwiseProduct(core::Vec3(u01(rng), u01(rng), u01(rng)));
    if (!checker.pointFree(p)) continue;
    const int nearest = g.nearest(p);
    if ((g.position(nearest) - p).norm() < 0.3) continue;
    connect(g.addVertex(p), 6);
  }
}

// The robot joins the roadmap: directly, else by an OMPL path to one of the nearest roadmap
// vertices, searched in the box spanned by the region and the robot, and at last (a far robot may
// have to fly around the structures in between) across the whole map with more time.
void InspectionPlanner::Plan::joinRobotToRoadmap() {
  if (!g.edges(root).empty() || g.size() <= 1) return;
  std::vector<std::pair<double, int>> by_distance;
  for (int v = 1; v < g.size(); ++v) by_distance.emplace_back((g.position(v) - robot).norm(), v);
  std::sort(by_distance.begin(), by_distance.end());
  struct Attempt {
    int target;
    core::Aabb search;
    double budget_s;
  };
  const core::Aabb spanned{region.min.cwiseMin(robot), region.max.cwiseMax(robot)};
  std::vector<Attempt> attempts;
  for (size_t k = 0; k < std::min<size_t>(3, by_distance.size()); ++k)
    attempts.push_back({by_distance[k].second, spanned, 0.2});
  attempts.push_back({by_distance[0].second, grid.bounds(), 1.0});
  for (const auto& attempt : attempts)
    if (joinRobot(attempt.target, attempt.search, attempt.budget_s, params.seed)) break;
}

// The first graph_vertices uniform vertices are also viewpoints: each with its best yaw and, where
// a gimbal allows, camera elevation (level, and half the FOV up and down).
void InspectionPlanner::Plan::uniformViewpoints(const FaceBuckets& faces, int uniform_count) {
  std::vector<double> pitches = {0.0};
  for (double pitch : {-params.camera.vfov / 2, params.camera.vfov / 2})
    if (const double clamped = params.camera.clampPitch(pitch); std::abs(clamped) > 1e-3) pitches.push_back(clamped);
  for (int v = 1; v < uniform_count; ++v) {
    const double toward = headingTo(g.position(v), semantic.box_pose.position);
    Viewpoint best{v, toward, 0.0, {}};
    for (int k = 0; k < params.yaw_samples; ++k) {
      const double yaw = core::wrapAngle(toward + 2 * M_PI * k / params.yaw_samples);
      for (double pitch : pitches) {
        auto seen = faces.visible(g.position(v), yaw, pitch);
        if (seen.size() > best.faces.size()) best = {v, yaw, pitch, std::move(seen)};
      }
    }
    if (!best.faces.empty()) viewpoints.push_back(std::move(best));
  }
}

// Face-directed viewpoints, aimed at faces fewer than `rounds` candidates see yet (a few tries
// each), round after round until the sample budget is spent: large meshes get as many as they
// need, and a second round gives the cover a choice between overlapping views.
void InspectionPlanner::Plan::faceDirectedViewpoints(const FaceBuckets& faces, const std::vector<uint32_t>& pending,
                                                     std::chrono::steady_clock::time_point deadline) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto& cam = params.camera;
  std::vector<uint8_t> candidates(semantic.faces.size(), 0);
  for (const auto& vp : viewpoints)
    for (uint32_t f : vp.faces) candidates[f] = static_cast<uint8_t>(std::min(255, candidates[f] + 1));
  // On a plane, a view along the normal at distance d inspects the disc of radius
  // min(d tan theta_max, sqrt(l_max^2 - d^2)): widest at d = l_max cos theta_max.
  const double widest_distance = std::clamp(cam.l_max * std::cos(cam.theta_max), search.min_view_distance, cam.l_max);
  std::vector<uint32_t> order_faces = pending;
  std::shuffle(order_faces.begin(), order_faces.end(), rng);
  int samples = 0;
  for (int round = 1; round <= params.candidate_rounds; ++round)
    for (uint32_t f : order_faces) {
      if (samples >= search.viewpoint_samples || std::chrono::steady_clock::now() >= deadline) break;
      for (int attempt = 0;
           attempt < search.tries_per_face && candidates[f] < round && samples < search.viewpoint_samples; ++attempt) {
        ++samples;
        const core::Vec3 c = semantic.centroid(f), n = semantic.normal(f);
        if (n.isZero()) break;
        // A direction within theta_max of the normal, at a distance the camera resolves. Most
        // samples sit near the normal at the distance whose footprint is widest; the rest spread
        // over the whole cone and range for faces in tight places.
        const bool widest = u01(rng) < kWidestShare;
        core::Vec3 dir;
        do {
          dir = core::Vec3(u01(rng) * 2 - 1, u01(rng) * 2 - 1, u01(rng) * 2 - 1);
        } while (dir.squaredNorm() > 1 || dir.squaredNorm() < 1e-6);
        const double spread = widest ? kWidestCone : search.cone;
        dir = (n + std::tan(cam.theta_max) * spread * u01(rng) * dir.normalized()).normalized();
        if (dir.dot(n) <= std::cos(cam.theta_max)) continue;
        const double dist =
            widest ? std::clamp(widest_distance * (0.85 + 0.3 * u01(rng)), search.min_view_distance, cam.l_max)
                   : search.min_view_distance + u01(rng) * (cam.l_max - search.min_view_distance);
        const core::Vec3 p = c + dir * dist;
        if (!grid.inside(p) || !checker.pointFree(p)) continue;
        const double yaw = headingTo(p, c), pitch = cam.clampPitch(elevationTo(p, c));
        auto seen = faces.visible(p, yaw, pitch);
        if (seen.empty()) continue;
        const int v = g.addVertex(p);
        if (connect(v, 3) == 0) continue;  // unreachable viewpoints are useless (vertex stays isolated)
        for (uint32_t s2 : seen) candidates[s2] = static_cast<uint8_t>(std::min(255, candidates[s2] + 1));
        viewpoints.push_back({v, yaw, pitch, std::move(seen)});
      }
    }
}

// A view no roadmap vertex sees directly (in a corridor, behind a pipe) is joined to the nearest
// vertex on the roadmap by a short OMPL path, a few per plan.
bool InspectionPlanner::Plan::joinViewpoint(int v) {
  if (joins_left <= 0) return false;
  --joins_left;
  const core::Vec3 p = g.position(v);
  int target = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int w = 0; w < g.size(); ++w)
    if (w != v && !g.edges(w).empty() && (g.position(w) - p).norm() < best)
      best = (g.position(w) - p).norm(), target = w;
  if (target < 0) return false;
  const core::Vec3 margin = core::Vec3::Constant(params.edge_max);
  const core::Aabb box{p.cwiseMin(g.position(target)) - margin, p.cwiseMax(g.position(target)) + margin};
  return join(v, target, {box.min.cwiseMax(grid.bounds().min), box.max.cwiseMin(grid.bounds().max)}, 0.05,
              params.seed + static_cast<uint64_t>(v));
}

// The faces no candidate sees after the random rounds get swap_sim --describe's systematic search
// (world_check.cpp), and more: directions on a grid within theta_max of the normal, at the
// distance of the widest footprint, halfway to l_max, the closest the search allows and closer
// (a narrow gap), the gimbal's pitch towards the face, a view off the roadmap joined to it. In a
// residual sweep only: in every plan it made tours 30-65 % longer for a few more faces.
void InspectionPlanner::Plan::systematicViewpoints(const FaceBuckets& faces, const std::vector<uint32_t>& pending,
                                                   std::chrono::steady_clock::time_point deadline) {
  const auto& cam = params.camera;
  std::vector<uint8_t> seen(semantic.faces.size(), 0);
  for (const auto& vp : viewpoints)
    for (uint32_t f : vp.faces) seen[f] = 1;
  const double closest = search.min_view_distance;
  const std::vector<double> distances = {std::clamp(cam.l_max * std::cos(cam.theta_max), closest, cam.l_max),
                                         0.5 * (closest + cam.l_max), closest, 0.75 * closest};
  std::vector<double> tilts;  // tan of the angle off the normal, seven steps across the cone
  for (int k = -3; k <= 3; ++k) tilts.push_back(std::tan(0.95 * cam.theta_max * k / 3.0));
  // Candidates snap to cell centres: neighbouring faces share most of them, and each cell's
  // collision check is made once (most of the cost where faces face unknown space).
  std::unordered_map<size_t, bool> free_at;
  for (uint32_t f : pending) {
    if (seen[f]) continue;
    if (std::chrono::steady_clock::now() >= deadline) break;
    const core::Vec3 c = semantic.centroid(f), n = semantic.normal(f);
    if (n.isZero()) continue;
    const core::Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    bool found = false;
    for (size_t d = 0; d < distances.size() && !found; ++d)
      for (size_t a = 0; a < tilts.size() && !found; ++a)
        for (size_t b = 0; b < tilts.size() && !found; ++b) {
          const core::Vec3 dir = (n + tilts[a] * t1 + tilts[b] * t2).normalized();
          const Index cell = grid.indexOf(c + dir * distances[d]);
          if (!grid.inside(cell)) continue;
          const core::Vec3 p = grid.centre(cell);
          const double yaw = headingTo(p, c), pitch = cam.clampPitch(elevationTo(p, c));
          if (!cam.sees(p, yaw, pitch, c, n)) continue;  // cheapest first: the camera's limits
          const auto [known, fresh] = free_at.try_emplace(grid.linear(cell), false);
          if (fresh) known->second = checker.pointFree(p);
          if (!known->second || occluded(grid, p, c, params.occlusion_end_margin)) continue;
          auto visible = faces.visible(p, yaw, pitch);
          const int v = g.addVertex(p);
          if (connect(v, 3) == 0 && !joinViewpoint(v)) continue;
          for (uint32_t s : visible) seen[s] = 1;
          viewpoints.push_back({v, yaw, pitch, std::move(visible)});
          found = true;
        }
  }
}

// The viewpoints the robot can reach. It may have joined a part of the roadmap that no viewpoint
// is on (a random roadmap around structures can fall apart): then it is joined by OMPL to the
// nearest viewpoints too.
std::vector<Viewpoint> InspectionPlanner::Plan::reachableViewpoints() {
  paths_from.assign(g.size(), {});
  have_paths.assign(g.size(), 0);
  const auto* from_root = &pathsFrom(root);
  const bool none_reachable = std::none_of(viewpoints.begin(), viewpoints.end(),
                                           [&](const Viewpoint& vp) { return from_root->reachable(vp.vertex); });
  if (none_reachable && !viewpoints.empty()) {
    std::vector<std::pair<double, int>> by_distance;
    for (const auto& vp : viewpoints) by_distance.emplace_back((g.position(vp.vertex) - robot).norm(), vp.vertex);
    std::sort(by_distance.begin(), by_distance.end());
    const core::Aabb spanned{region.min.cwiseMin(robot), region.max.cwiseMax(robot)};
    for (size_t k = 0; k < std::min<size_t>(3, by_distance.size()); ++k)
      if (joinRobot(by_distance[k].second, k == 0 ? grid.bounds() : spanned, k == 0 ? 1.0 : 0.3, params.seed + k))
        break;
    paths_from.assign(g.size(), {});  // the graph grew: every path anew
    have_paths.assign(g.size(), 0);
    from_root = &pathsFrom(root);
  }
  std::vector<Viewpoint> reachable;
  for (auto& vp : viewpoints)
    if (from_root->reachable(vp.vertex)) reachable.push_back(std::move(vp));
  return reachable;
}

const ShortestPaths& InspectionPlanner::Plan::pathsFrom(int v) {
  if (!have_paths[v]) {
    paths_from[v] = dijkstra(g, v);
    have_paths[v] = 1;
  }
  return paths_from[v];
}

// Rest to rest under the speed and acceleration limits.
double InspectionPlanner::Plan::flightTime(double distance) const {
  const double v = params.speed, a = params.acceleration;
  return distance < v * v / a ? 2.0 * std::sqrt(distance / a) : distance / v + v / a;
}

Cover InspectionPlanner::Plan::randomCover(const std::vector<Viewpoint>& reachable, double coverable_area) {
  std::vector<uint8_t> covered(semantic.faces.size(), 0);
  Cover cover;
  std::vector<size_t> gains(reachable.size());
  double covered_area = 0;
  while (covered_area < search.cover_share * coverable_area) {
    std::vector<int> order;
    for (size_t i = 0; i < reachable.size(); ++i) {
      gains[i] = 0;
      for (uint32_t f : reachable[i].faces) gains[i] += !covered[f];
      if (gains[i] > 0) order.push_back(static_cast<int>(i));
    }
    if (order.empty()) break;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return gains[a] > gains[b]; });
    const size_t top = std::max<size_t>(1, static_cast<size_t>(std::ceil(params.top_share * order.size())));
    const int chosen = order[std::uniform_int_distribution<size_t>(0, top - 1)(rng)];
    cover.picks.push_back(chosen);
    for (uint32_t f : reachable[chosen].faces)
      if (!covered[f]) {
        covered[f] = 1;
        ++cover.covered;
        covered_area += semantic.area(f);
      }
  }
  // Drop picks made redundant by later ones (the usual set-cover clean-up): the latest, smallest
  // picks go first.
  std::vector<int> multiplicity(semantic.faces.size(), 0);
  for (int c : cover.picks)
    for (uint32_t f : reachable[c].faces) ++multiplicity[f];
  for (size_t i = cover.picks.size(); i-- > 0;) {
    const auto& faces = reachable[cover.picks[i]].faces;
    if (std::all_of(faces.begin(), faces.end(), [&](uint32_t f) { return multiplicity[f] > 1; })) {
      for (uint32_t f : faces) --multiplicity[f];
      cover.picks.erase(cover.picks.begin() + static_cast<long>(i));
    }
  }
  return cover;
}

// Open tour from the robot over execution times: a leg takes as long as the longer of its flight
// (from rest to rest) and its turn (the yaw turns on the way).
double InspectionPlanner::Plan::tourCost(const std::vector<Viewpoint>& reachable, const Cover& cover, uint64_t seed,
                                         std::vector<int>& order) {
  const size_t n = cover.picks.size() + 1;
  std::vector<double> d(n * n, 0.0);
  std::vector<int> nodes = {root};
  std::vector<double> yaws = {robot_yaw};
  for (int c : cover.picks) {
    nodes.push_back(reachable[c].vertex);
    yaws.push_back(reachable[c].yaw);
  }
  for (size_t a = 0; a < n; ++a) {
    const auto& sp = pathsFrom(nodes[a]);
    for (size_t b = 0; b < n; ++b) d[a * n + b] = a == b ? 0.0 : sp.distance[nodes[b]];
  }
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b)
      d[a * n + b] = d[b * n + a] = std::max(flightTime(std::min(d[a * n + b], d[b * n + a])),
                                             std::abs(core::wrapAngle(yaws[a] - yaws[b])) / params.yaw_rate);
  tsp::SolverParams tp;
  tp.time_budget_ms = params.tsp_time_ms;
  tp.seed = seed;
  const auto tour = tsp::solvePath(tsp::DistanceMatrix(n, d), 0, tp);
  order.assign(tour.order.begin(), tour.order.end());
  return tour.length;
}

// The path: shortest G_I paths between consecutive viewpoints, shortcut where the straight line is
// free. A multirotor need not face where it flies: the yaw turns towards the next viewpoint's yaw
// on the way, so the camera is ready on arrival and the vehicle never slows to swing it.
PlannedPath InspectionPlanner::Plan::pathThrough(const std::vector<Viewpoint>& reachable, const Cover& cover,
                                                 const std::vector<int>& order, std::vector<int>& viewpoint_indices) {
  PlannedPath path;
  path.points.push_back(robot);
  path.yaws.push_back(robot_yaw);
  path.pitches.push_back(0.0);
  int at = root;
  for (size_t i = 1; i < order.size(); ++i) {
    const auto& vp = reachable[cover.picks[order[i] - 1]];
    const auto leg = pathsFrom(at).pathTo(vp.vertex);
    std::vector<core::Vec3> points;
    for (int v : leg) points.push_back(g.position(v));
    size_t from = 0;
    while (from + 1 < points.size()) {
      size_t to = points.size() - 1;
      while (to > from + 1 && !checker.segmentFree(points[from], points[to])) --to;
      path.points.push_back(points[to]);
      path.yaws.push_back(vp.yaw);
      path.pitches.push_back(vp.pitch);
      from = to;
    }
    viewpoint_indices.push_back(static_cast<int>(path.points.size()) - 1);
    at = vp.vertex;
  }
  return path;
}

InspectionResult InspectionPlanner::plan(const OccupancyGrid& grid, const SemanticModel& semantic,
                                         const core::Vec3& robot, double robot_yaw,
                                         std::chrono::steady_clock::time_point deadline, int effort) {
  const auto started = std::chrono::steady_clock::now();
  InspectionResult result;
  auto done = [&](PlanOutcome o, const std::string& why) { return finishPlan(result, o, why, started); };
  if (const auto problem = semantic.validate(); !problem.empty())
    return done(PlanOutcome::kNoPath, "semantic mesh: " + problem);
  std::vector<uint32_t> pending;
  for (uint32_t f = 0; f < semantic.faces.size(); ++f)
    if (!semantic.inspected[f] && semantic.area(f) > 1e-9) pending.push_back(f);
  result.faces_to_inspect = pending.size();
  if (pending.empty()) return done(PlanOutcome::kNoGain, "every face is inspected");

  // G_I: the roadmap, the robot joined to it directly or by an OMPL path, then the viewpoints.
  Plan p(*this, grid, semantic, robot, robot_yaw, searchFor(params_, effort));
  p.prepare(inspectionRegion(semantic, params_, grid));
  p.sampleRoadmap();
  p.joinRobotToRoadmap();
  const FaceBuckets faces(semantic, pending, params_, grid);
  p.uniformViewpoints(faces, std::min(p.g.size(), params_.graph_vertices + 1));
  p.faceDirectedViewpoints(faces, pending, deadline);
  if (effort > 0) {  // a residual sweep: what is left is worth a thorough search (and its verdict)
    p.joins_left = 8 * std::clamp(effort, 1, 3);
    p.systematicViewpoints(faces, pending, deadline);
  }
  result.graph_vertices = p.g.size();
  p.coverAndOrder(p.reachableViewpoints(), pending, deadline, result);
  return done(result.outcome, result.reason);
}

void InspectionPlanner::Plan::coverAndOrder(const std::vector<Viewpoint>& reachable,
                                            const std::vector<uint32_t>& pending,
                                            std::chrono::steady_clock::time_point deadline, InspectionResult& result) {
  auto done = [&](PlanOutcome o, std::string why) {
    result.outcome = o;
    result.reason = std::move(why);
  };
  // Residual surface: faces no viewpoint reachable from the robot inspects.
  std::vector<uint8_t> coverable(semantic.faces.size(), 0);
  for (const auto& vp : reachable)
    for (uint32_t f : vp.faces) coverable[f] = 1;
  for (uint32_t f : pending)
    if (!coverable[f]) result.residual.push_back(f);
  result.residual_faces = result.residual.size();
  if (reachable.empty()) {
    // Viewpoints that exist but cannot be reached mean the robot is cut off (try again from
    // elsewhere); none at all with the robot on the roadmap means what is left is residual.
    if (g.edges(root).empty()) return done(PlanOutcome::kNoPath, "the robot cannot reach the inspection roadmap");
    if (!viewpoints.empty()) return done(PlanOutcome::kNoPath, "no viewpoint is reachable from the robot");
    return done(PlanOutcome::kNoGain,
                std::to_string(pending.size()) + " faces left are residual: no collision-free viewpoint inspects them");
  }
  // A few faces left over are not worth a tour of the whole semantic.
  double coverable_area = 0, mesh_area = 0;
  for (uint32_t f = 0; f < semantic.faces.size(); ++f) {
    mesh_area += semantic.area(f);
    if (coverable[f]) coverable_area += semantic.area(f);
  }
  if (coverable_area < search.min_tour_share * mesh_area)
    return done(PlanOutcome::kNoGain, "the faces a viewpoint still inspects are " +
                                          std::to_string(100.0 * coverable_area / mesh_area).substr(0, 4) +
                                          " % of the mesh: not worth a tour");
  // k randomised covers, each ordered by an open tour from the robot: the cheapest wins.
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<int> best_order;
  Cover best_cover;
  for (int k = 0; k < params.candidate_tours && (k == 0 || std::chrono::steady_clock::now() < deadline); ++k) {
    ++result.candidate_tours;
    const Cover cover = randomCover(reachable, coverable_area);
    std::vector<int> order;
    const double cost = tourCost(reachable, cover, params.seed + static_cast<uint64_t>(k), order);
    result.candidate_costs.push_back(cost);
    if (cost < best_cost) {
      result.chosen_tour = k;
      best_cost = cost;
      best_order = std::move(order);
      best_cover = cover;
    }
  }
  result.path = pathThrough(reachable, best_cover, best_order, result.viewpoint_indices);
  result.cost_s = best_cost;
  result.faces_covered = best_cover.covered;
  done(PlanOutcome::kFound, "");
}

}  // namespace swap::planner
