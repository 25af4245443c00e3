// Benchmark: semantics inspection planning (InspectionPlanner::plan, k = 10 candidate tours) and
// one hole coverage step (HoleCoveragePlanner::plan) for every semantic of the default world.
// Prints one JSON object on stdout.
//
//   swap_bench_inspection [--world W] [--scans N] [--inspection-runs N] [--hole-runs N]
//                         [--edge M | --no-subdivide] [--gimbal MIN_DEG MAX_DEG] [--json]
//
// Map: the simulator's lidar from the start pose and poses on a loop in view of it, integrated
// into an OcTree (0.2 m) by the mapping core and mirrored into the planner's OccupancyGrid.
// Semantic meshes: the ground-truth triangles of each semantic (coincident vertices merged),
// refined until no edge is longer than --edge (default 0.2 m * sqrt 2, conforming red-green
// splits), nothing inspected, box from the vertices' principal axes, hole edges = boundary edges.
// Hole coverage also runs on a copy with the faces on the +x side of the mesh centre removed.
// Phases from outside: inspection with k = 1 (graph + visibility + one cover and tour).
#include "bench/bench_support.hpp"
#include "mapping/cloud_filter.hpp"
#include "mapping/integrator.hpp"
#include "planner/camera_model.hpp"
#include "planner/collision.hpp"
#include "planner/hole_coverage_planner.hpp"
#include "planner/inspection_planner.hpp"
#include "planner/occupancy_grid.hpp"
#include "planner/semantic_model.hpp"
#include "sim/lidar.hpp"
#include "sim/ray_caster.hpp"
#include "sim/world.hpp"

#include <Eigen/Eigenvalues>
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

using namespace swap;
using namespace swap::bench;
using swap::planner::outcomeName;

// ------------------------------------------------------------------------- semantic meshes

struct Mesh {
  std::vector<core::Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> faces;
};

uint64_t edgeKey(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

/// Triangles of one semantic with coincident vertices (1 mm) merged; degenerate faces dropped.
Mesh extractSemantic(const sim::TriangleSoup& soup, int32_t id) {
  Mesh m;
  std::unordered_map<uint64_t, uint32_t> by_pos;  // quantized position -> vertex
  auto vertex = [&](const Eigen::Vector3d& p) {
    const int64_t q[3] = {std::llround(p.x() * 1000), std::llround(p.y() * 1000), std::llround(p.z() * 1000)};
    const uint64_t key = (uint64_t(q[0] & 0x1FFFFF) << 42) | (uint64_t(q[1] & 0x1FFFFF) << 21) | uint64_t(q[2] & 0x1FFFFF);
    auto [it, added] = by_pos.emplace(key, uint32_t(m.vertices.size()));
    if (added) m.vertices.push_back(p);
    return it->second;
  };
  for (size_t t = 0; t < soup.size(); ++t) {
    if (soup.triangle_semantic[t] != id) continue;
    std::array<uint32_t, 3> f{vertex(soup.corner(t, 0)), vertex(soup.corner(t, 1)), vertex(soup.corner(t, 2))};
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) continue;
    m.faces.push_back(f);
  }
  return m;
}

/// Conforming refinement: every edge is split into ceil(length / max_edge) equal segments (the
/// points shared by both faces of the edge), and each face is re-triangulated without interior
/// points by zipping its longest edge a-b against the chain a-c-b. The tessellated primitives'
/// long thin strips become ladders of ~max_edge rungs; no T-junctions, no zero-area faces.
void refine(Mesh& m, double max_edge, size_t max_faces) {
  std::unordered_map<uint64_t, std::vector<uint32_t>> splits;  // edge (lo, hi) -> points lo..hi
  auto chain = [&](uint32_t u, uint32_t v) {
    const uint32_t lo = std::min(u, v), hi = std::max(u, v);
    auto it = splits.find(edgeKey(lo, hi));
    if (it == splits.end()) {
      const int n = std::max(1, int(std::ceil((m.vertices[hi] - m.vertices[lo]).norm() / max_edge - 1e-9)));
      std::vector<uint32_t> pts{lo};
      for (int k = 1; k < n; ++k) {
        pts.push_back(uint32_t(m.vertices.size()));
        m.vertices.push_back(m.vertices[lo] + (m.vertices[hi] - m.vertices[lo]) * (double(k) / n));
      }
      pts.push_back(hi);
      it = splits.emplace(edgeKey(lo, hi), std::move(pts)).first;
    }
    std::vector<uint32_t> out = it->second;
    if (u != lo) std::reverse(out.begin(), out.end());
    return out;
  };
  std::vector<std::array<uint32_t, 3>> out;
  for (const auto& f : m.faces) {
    if (out.size() >= max_faces) {
      out.push_back(f);
      continue;
    }
    int k = 0;
    double l_best = -1;
    for (int e = 0; e < 3; ++e) {
      const double l = (m.vertices[f[e]] - m.vertices[f[(e + 1) % 3]]).norm();
      if (l > l_best) {
        l_best = l;
        k = e;
      }
    }
    const uint32_t a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
    const std::vector<uint32_t> P = chain(a, b);
    std::vector<uint32_t> Q = chain(a, c);
    const auto cb = chain(c, b);
    Q.insert(Q.end(), cb.begin() + 1, cb.end());
    const size_t n = P.size() - 1, mq = Q.size() - 1;
    if (n == 1 && mq == 2) {  // nothing split
      out.push_back(f);
      continue;
    }
    // Arc-length parameters along both chains.
    auto params = [&](const std::vector<uint32_t>& ch) {
      std::vector<double> t(ch.size(), 0.0);
      for (size_t i = 1; i < ch.size(); ++i) t[i] = t[i - 1] + (m.vertices[ch[i]] - m.vertices[ch[i - 1]]).norm();
      for (auto& x : t) x /= std::max(1e-12, t.back());
      return t;
    };
    const auto tp = params(P), tq = params(Q);
    size_t i = 0, j = 0;
    auto emit = [&](uint32_t x, uint32_t y, uint32_t z) {
      if (x != y && y != z && z != x) out.push_back({x, y, z});
    };
    while (i < n || j < mq) {
      const bool can_p = i < n && !(i + 1 == n && j + 1 < mq);
      const bool can_q = j < mq && !(j + 1 == mq && i + 1 < n) && !(i == 0 && j >= 1);
      bool take_p;
      if (can_p && can_q) take_p = tp[i + 1] <= tq[j + 1];
      else if (can_p || can_q) take_p = can_p;
      else break;  // cannot happen for n >= 2 (see the rules above)
      if (take_p) {
        emit(P[i], P[i + 1], Q[j]);
        ++i;
      } else {
        emit(P[i], Q[j + 1], Q[j]);
        ++j;
      }
    }
  }
  m.faces = std::move(out);
}

/// SemanticModel: nothing inspected, PCA box, hole edges = edges used by exactly one face.
planner::SemanticModel toModel(uint32_t id, const Mesh& m) {
  planner::SemanticModel s;
  s.id = id;
  // Keep only referenced vertices (faces may have been removed).
  std::vector<int64_t> remap(m.vertices.size(), -1);
  for (const auto& f : m.faces) {
    std::array<uint32_t, 3> g;
    for (int k = 0; k < 3; ++k) {
      if (remap[f[k]] < 0) {
        remap[f[k]] = int64_t(s.vertices.size());
        s.vertices.push_back(m.vertices[f[k]]);
      }
      g[k] = uint32_t(remap[f[k]]);
    }
    s.faces.push_back(g);
  }
  s.inspected.assign(s.faces.size(), 0);

  std::unordered_map<uint64_t, std::pair<int, planner::BoundaryEdge>> uses;
  for (uint32_t fi = 0; fi < s.faces.size(); ++fi)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = s.faces[fi][k], b = s.faces[fi][(k + 1) % 3];
      auto& u = uses[edgeKey(a, b)];
      if (u.first++ == 0) u.second = {a, b, fi};
    }
  for (const auto& [key, u] : uses)
    if (u.first == 1) s.hole_edges.push_back(u.second);
  std::sort(s.hole_edges.begin(), s.hole_edges.end(),
            [](const auto& x, const auto& y) { return x.face != y.face ? x.face < y.face : x.v0 < y.v0; });

  const core::Vec3 mean = s.meshCentre();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& v : s.vertices) cov += (v - mean) * (v - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d r = eig.eigenvectors();
  if (r.determinant() < 0) r.col(0) = -r.col(0);
  core::Vec3 lo = core::Vec3::Constant(1e300), hi = core::Vec3::Constant(-1e300);
  for (const auto& v : s.vertices) {
    const core::Vec3 l = r.transpose() * (v - mean);
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(l);
  }
  s.box_pose.position = mean + r * (0.5 * (lo + hi));
  s.box_pose.orientation = core::Quat(r).normalized();
  s.box_half_extent = 0.5 * (hi - lo);
  return s;
}

Mesh withoutPlusXSide(const Mesh& m) {
  core::Vec3 c = core::Vec3::Zero();
  for (const auto& v : m.vertices) c += v;
  c /= double(std::max<size_t>(1, m.vertices.size()));
  Mesh out;
  out.vertices = m.vertices;
  for (const auto& f : m.faces)
    if ((m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]).x() / 3.0 <= c.x()) out.faces.push_back(f);
  return out;
}

double meanEdge(const Mesh& m) {
  double sum = 0;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) sum += (m.vertices[f[k]] - m.vertices[f[(k + 1) % 3]]).norm();
  return m.faces.empty() ? 0.0 : sum / double(3 * m.faces.size());
}

struct Counts {
  std::map<std::string, int> outcomes, reasons;
  void add(planner::PlanOutcome o, const std::string& reason) {
    outcomes[outcomeName(o)]++;
    if (!reason.empty()) reasons[reason]++;
  }
  /// Adds "outcomes" and "reasons" (by name, sorted) to j.
  void addTo(Json& j) const {
    j["outcomes"] = Json::object();
    for (const auto& [k, v] : outcomes) j["outcomes"][k] = v;
    j["reasons"] = Json::object();
    for (const auto& [k, v] : reasons) j["reasons"][k] = v;
  }
};

/// A number to `prec` decimals, as the old "%.*f" text printed it.
Json num(double v, int prec = 2) { return rounded(v, prec); }

struct HoleRun {
  std::vector<double> ms;
  Counts counts;
  double boundary_edges = 0, edges_with_viewpoint = 0, selected_viewpoints = 0;
};

HoleRun runHole(const planner::OccupancyGrid& grid, const planner::SemanticModel& s, const core::Vec3& robot,
                double yaw, const planner::CollisionParams& cp, const planner::HoleCoverageParams& hp, int runs) {
  HoleRun r;
  planner::HoleCoveragePlanner hc(hp, cp);
  std::vector<double> ev, sv;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    const auto res = hc.plan(grid, s, robot, yaw);
    r.ms.push_back(msSince(t0));
    r.counts.add(res.outcome, res.reason);
    r.boundary_edges = double(res.boundary_edges);
    ev.push_back(double(res.edges_with_viewpoint));
    sv.push_back(double(res.selected_viewpoints));
  }
  r.edges_with_viewpoint = median(ev);
  r.selected_viewpoints = median(sv);
  return r;
}

Json holeJson(const HoleRun& r, size_t faces) {
  Json j;
  j["faces"] = faces;
  j["runs"] = r.ms.size();
  j["median_ms"] = num(median(r.ms));
  j["p90_ms"] = num(quantile(r.ms, 0.9));
  j["boundary_edges"] = num(r.boundary_edges, 0);
  j["edges_with_viewpoint_median"] = num(r.edges_with_viewpoint, 1);
  j["selected_viewpoints_median"] = num(r.selected_viewpoints, 1);
  r.counts.addTo(j);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::string world_file = defaultWorldFile();
  size_t scans = 30;
  int inspection_runs = 5, hole_runs = 10;
  double max_edge = 0.2 * std::sqrt(2.0);
  bool subdivide = true;
  std::pair<double, double> gimbal_deg{0, 0};  // min, max pitch
  const double resolution = 0.2;
  CLI::App app{"Inspection benchmark: semantics inspection planning and one hole coverage step per semantic of a world."};
  addCommonOptions(app);
  addWorldOption(app, world_file);
  app.add_option("--scans", scans, "lidar scans integrated into the map")->check(atLeast(1));
  app.add_option("--inspection-runs", inspection_runs, "inspection plans (k = 10) per semantic")->check(atLeast(1));
  app.add_option("--hole-runs", hole_runs, "hole coverage steps per semantic and mesh")->check(atLeast(1));
  CLI::Option* edge = app.add_option("--edge", max_edge, "refine the semantic meshes to edges <= M [m]")
                          ->type_name("M")
                          ->check(greaterThan(0.01));
  bool no_subdivide = false;
  app.add_flag("--no-subdivide", no_subdivide, "the ground-truth triangles as they are")->excludes(edge);
  app.add_option("--gimbal", gimbal_deg, "camera pitch range [deg] (default 0 0: fixed camera)")
      ->type_name("MIN_DEG MAX_DEG");
  if (const auto code = core::parseCommandLine(app, argc, argv)) return *code;
  subdivide = !no_subdivide;
  const double pitch_min_deg = gimbal_deg.first, pitch_max_deg = gimbal_deg.second;

  std::fprintf(stderr, "loading %s...\n", world_file.c_str());
  const sim::World world = sim::loadWorld(world_file);
  const sim::RayCaster caster(world.soup, 2);
  const sim::Lidar lidar(caster, sim::LidarParams{});
  const auto poses = lidarPoses(world, caster, scans);

  WorldMap map(world, lidar.params().sensor.max_range_m, resolution);
  for (size_t i = 0; i < poses.size(); ++i) map.integrate(lidar.scan(poses[i], i, 0.0, 2));
  const core::Aabb bounds{world.bounds.min(), world.bounds.max()};
  planner::OccupancyGrid grid(bounds, resolution);
  grid.assign(map.tree());
  std::fprintf(stderr, "map from %zu scans: free %llu occupied %llu cells\n", poses.size(),
               (unsigned long long)grid.count(planner::Cell::kFree), (unsigned long long)grid.count(planner::Cell::kOccupied));

  planner::CollisionParams cp;
  planner::InspectionParams ip;
  ip.candidate_tours = 10;
  // The camera of config/sim.yaml: 2592 x 1496 px over 120 x 90 deg, r_min 20.67 px/cm^2.
  ip.camera.l_max = planner::InspectionCamera::lMaxFor(20.67, 2592, 1496, ip.camera.hfov, ip.camera.vfov);
  ip.camera.min_pitch = pitch_min_deg * M_PI / 180;
  ip.camera.max_pitch = pitch_max_deg * M_PI / 180;
  planner::InspectionParams ip1 = ip;
  ip1.candidate_tours = 1;
  planner::HoleCoverageParams hp;

  planner::CollisionChecker strict(grid, cp);
  strict.prepare(bounds, core::Vec3::Constant(1e6));  // unknown space blocked everywhere

  std::vector<double> insp_all, insp_cpu_all, hole_all, hole_cut_all;
  double load_start[3] = {0, 0, 0}, load_end[3] = {0, 0, 0};
  getloadavg(load_start, 3);
  Json entries = Json::array();
  for (const auto& info : world.semantics()) {
    Mesh mesh = extractSemantic(world.soup, info.id);
    const size_t raw_faces = mesh.faces.size();
    if (subdivide) refine(mesh, max_edge, 400000);
    const auto model = toModel(uint32_t(info.id), mesh);
    const auto cut = toModel(uint32_t(info.id), withoutPlusXSide(mesh));

    // A free robot position near the semantic: around its box, at 1..3 m from its surface box.
    std::mt19937_64 rng(1000 + info.id);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    core::Vec3 robot = core::Vec3::Constant(std::nan(""));
    int tries = 0;
    for (; tries < 50000; ++tries) {
      const double grow = 1.0 + (u(rng) + 1);  // 1..3 m beyond the box
      const core::Vec3 local(u(rng) * (model.box_half_extent.x() + grow), u(rng) * (model.box_half_extent.y() + grow),
                             u(rng) * (model.box_half_extent.z() + grow));
      const core::Vec3 p = model.box_pose.position + model.box_pose.orientation * local;
      if (!bounds.contains(p) || p.z() < 0.5) continue;
      if (strict.pointFree(p)) {
        robot = p;
        break;
      }
    }
    Json e;
    e["id"] = info.id;
    e["class"] = info.semantic_class;
    e["raw_faces"] = raw_faces;
    e["faces"] = model.faces.size();
    e["mean_edge_m"] = num(meanEdge(mesh), 3);
    e["area_m2"] = num(info.area_m2, 1);
    e["box_half_extent_m"] = {num(model.box_half_extent.x()), num(model.box_half_extent.y()), num(model.box_half_extent.z())};
    if (!robot.allFinite()) {
      std::fprintf(stderr, "semantic %d: no free robot position found near it\n", info.id);
      e["robot_position_found"] = false;
      entries.push_back(std::move(e));
      continue;
    }
    const double yaw = std::atan2(model.box_pose.position.y() - robot.y(), model.box_pose.position.x() - robot.x());
    e["robot"] = {num(robot.x()), num(robot.y()), num(robot.z())};
    e["robot_distance_to_box_centre_m"] = num((robot - model.box_pose.position).norm());

    // Inspection, k = 10.
    planner::InspectionPlanner insp(ip, cp);
    std::vector<double> ms, cpu, covered, residual, pending, vertices, cost;
    Counts counts;
    for (int i = 0; i < inspection_runs; ++i) {
      const double c0 = cpuMs();
      const auto t0 = Clock::now();
      const auto res = insp.plan(grid, model, robot, yaw);
      ms.push_back(msSince(t0));
      cpu.push_back(cpuMs() - c0);
      counts.add(res.outcome, res.reason);
      covered.push_back(double(res.faces_covered));
      residual.push_back(double(res.residual_faces));
      pending.push_back(double(res.faces_to_inspect));
      vertices.push_back(res.graph_vertices);
      cost.push_back(res.cost_s);
      double turn = 0;
      for (size_t k = 1; k < res.path.yaws.size(); ++k) turn += std::abs(core::wrapAngle(res.path.yaws[k] - res.path.yaws[k - 1]));
      std::fprintf(stderr,
                   "semantic %d (%zu faces) inspection run %d: %.1f ms, %s, covered %zu residual %zu, %zu viewpoints, "
                   "%.1f m, turn %.0f deg, cost %.1f s\n",
                   info.id, model.faces.size(), i, ms.back(), outcomeName(res.outcome), res.faces_covered,
                   res.residual_faces, res.viewpoint_indices.size(), res.path.length(), core::radToDeg(turn), res.cost_s);
    }
    insp_all.insert(insp_all.end(), ms.begin(), ms.end());
    insp_cpu_all.insert(insp_cpu_all.end(), cpu.begin(), cpu.end());
    // Phase split from outside: k = 1.
    planner::InspectionPlanner insp1(ip1, cp);
    std::vector<double> ms1;
    for (int i = 0; i < std::max(3, inspection_runs / 2); ++i) {
      const auto t0 = Clock::now();
      insp1.plan(grid, model, robot, yaw);
      ms1.push_back(msSince(t0));
    }
    const double per_tour = (median(ms) - median(ms1)) / double(ip.candidate_tours - 1);
    Json inspection;
    inspection["runs"] = ms.size();
    inspection["median_ms"] = num(median(ms));
    inspection["p90_ms"] = num(quantile(ms, 0.9));
    inspection["cpu_median_ms"] = num(median(cpu));
    inspection["faces_to_inspect"] = num(median(pending), 0);
    inspection["faces_covered_median"] = num(median(covered), 0);
    inspection["residual_faces_median"] = num(median(residual), 0);
    inspection["graph_vertices_median"] = num(median(vertices), 0);
    inspection["tour_cost_s_median"] = num(median(cost), 1);
    counts.addTo(inspection);
    inspection["k1_median_ms"] = num(median(ms1));
    inspection["per_extra_tour_ms"] = num(per_tour);
    inspection["graph_visibility_share"] = num(median(ms) > 0 ? (median(ms1) - per_tour) / median(ms) : 0, 3);

    // Phase estimate from outside: the visibility sets L_i (camera model + occlusion ray cast
    // against every face), the planner's inner loop, for 200 free poses in the inspection
    // region, scaled to the (graph_vertices x yaw_samples + viewpoint_samples) evaluations of one plan.
    double visibility_ms = 0;
    {
      const double grow = ip.camera.l_max + ip.box_margin;
      std::vector<std::pair<core::Vec3, double>> vp;
      for (int t = 0; t < 200000 && vp.size() < 200; ++t) {
        const core::Vec3 local(u(rng) * (model.box_half_extent.x() + grow), u(rng) * (model.box_half_extent.y() + grow),
                               u(rng) * (model.box_half_extent.z() + grow));
        const core::Vec3 p = model.box_pose.position + model.box_pose.orientation * local;
        if (bounds.contains(p) && strict.pointFree(p)) vp.push_back({p, M_PI * u(rng)});
      }
      size_t seen = 0;
      const auto t0 = Clock::now();
      for (const auto& [p, y] : vp)
        for (uint32_t f = 0; f < model.faces.size(); ++f) {
          const core::Vec3 c = model.centroid(f);
          if (ip.camera.sees(p, y, 0.0, c, model.normal(f)) && !planner::occluded(grid, p, c, ip.occlusion_end_margin)) ++seen;
        }
      const double per_pose = vp.empty() ? 0.0 : msSince(t0) / double(vp.size());
      visibility_ms = per_pose * double(ip.graph_vertices * ip.yaw_samples + ip.viewpoint_samples);
      (void)seen;
    }
    inspection["phase_visibility_estimate_ms"] = num(visibility_ms);
    e["inspection"] = std::move(inspection);

    // Hole coverage: the mesh as is, and with the +x side removed.
    const auto intact = runHole(grid, model, robot, yaw, cp, hp, hole_runs);
    const auto holed = runHole(grid, cut, robot, yaw, cp, hp, hole_runs);
    hole_all.insert(hole_all.end(), intact.ms.begin(), intact.ms.end());
    hole_cut_all.insert(hole_cut_all.end(), holed.ms.begin(), holed.ms.end());
    std::fprintf(stderr, "semantic %d hole coverage: intact %.2f ms (%zu edges), cut %.2f ms (%.0f edges)\n", info.id,
                 median(intact.ms), model.hole_edges.size(), median(holed.ms), holed.boundary_edges);
    e["hole_coverage"] = holeJson(intact, model.faces.size());
    e["hole_coverage_cut"] = holeJson(holed, cut.faces.size());
    entries.push_back(std::move(e));
  }

  Json js;
  js["bench"] = "inspection";
  js["world"] = world_file;
  js["resolution_m"] = num(resolution, 2);
  js["scans"] = poses.size();
  js["subdivided"] = subdivide;
  js["max_edge_m"] = num(max_edge, 3);
  js["candidate_tours"] = ip.candidate_tours;
  js["l_max_m"] = num(ip.camera.l_max, 3);
  js["tsp_time_ms"] = num(ip.tsp_time_ms, 0);
  js["semantics"] = std::move(entries);
  const double im = median(insp_all), hm = median(hole_cut_all);
  getloadavg(load_end, 3);
  js["inspection_median_ms"] = num(im);
  js["inspection_p90_ms"] = num(quantile(insp_all, 0.9));
  js["inspection_cpu_median_ms"] = num(median(insp_cpu_all));
  js["load_average_1min_start"] = num(load_start[0]);
  js["load_average_1min_end"] = num(load_end[0]);
  js["hole_coverage_median_ms"] = num(hm);
  js["hole_coverage_p90_ms"] = num(quantile(hole_cut_all, 0.9));
  js["hole_coverage_intact_median_ms"] = num(median(hole_all));
  js["paper_inspection_median_ms"] = 2689;
  js["paper_hole_coverage_median_ms"] = 27;
  js["target_inspection_median_ms"] = 270;
  js["target_hole_coverage_median_ms"] = 27;
  js["meets_inspection_target"] = im <= 270;
  js["meets_hole_coverage_target"] = hm <= 27;
  printJson(js);
  return 0;
}
