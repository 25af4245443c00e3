// Benchmark: one exploration planning iteration (ExplorationPlanner::plan with FCL validation) on
// maps of the default world at several stages of exploration. Prints one JSON object on stdout.
//
//   swap_bench_exploration [--world W] [--stages 1,5,20] [--iterations N] [--positions P] [--json]
//
// Maps: the simulator's lidar (64 x 1024, 360 x 90 deg, 50 m) from the world's start pose and
// poses on a loop in view of it (bench::lidarPoses, as bench::SimLidarSource), integrated into an OcTree
// (0.2 m) by the mapping core and mirrored into the planner's OccupancyGrid. Per stage a fresh
// planner is asked from several robot positions in turn (its global graph grows as in a mission).
// Phases are timed from outside: the collision mask, the gain of a full local graph (180
// viewpoints) on ray trees and, for comparison, with every ray cast on its own, the FCL check of
// the returned path.
#include "bench/bench_support.hpp"
#include "mapping/cloud_filter.hpp"
#include "mapping/integrator.hpp"
#include "planner/collision.hpp"
#include "planner/exploration_planner.hpp"
#include "planner/gain.hpp"
#include "planner/graph.hpp"
#include "planner/occupancy_grid.hpp"
#include "sim/lidar.hpp"
#include "sim/ray_caster.hpp"
#include "sim/world.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace swap;
using namespace swap::bench;
using swap::planner::outcomeName;

struct StageReport {
  int scans = 0;
  std::vector<double> ms, cpu_ms, vertices, frontiers, compute_ms;
  std::map<std::string, int> outcomes;
  std::map<std::string, int> reasons;
  int global = 0, homing = 0, fcl_failed_after = 0;
  double first_call_ms = 0;
  std::vector<double> prepare_ms, graph_ms, gain_ms, gain_cpu_ms, gain_rays_ms, gain_tree_to_rays, fcl_path_ms,
      phase_vertices;
  uint64_t free_cells = 0, occupied_cells = 0, unknown_cells = 0;
  int positions = 0;
  int origins_in_collision = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string world_file = defaultWorldFile();
  std::vector<int> stages{1, 5, 20};
  int iterations = 15;
  int positions_per_stage = 5;
  const double resolution = 0.2;
  CLI::App app{"Exploration benchmark: one exploration planning iteration on maps at several stages of exploration."};
  addCommonOptions(app);
  addWorldOption(app, world_file);
  app.add_option("--stages", stages, "scans integrated into the map of each stage, comma-separated")
      ->delimiter(',')
      ->check(atLeast(1));
  app.add_option("--iterations", iterations, "planning iterations per stage")->check(atLeast(1));
  app.add_option("--positions", positions_per_stage, "robot positions per stage")->check(atLeast(1));
  if (const auto code = core::parseCommandLine(app, argc, argv)) return *code;
  std::sort(stages.begin(), stages.end());

  std::fprintf(stderr, "loading %s...\n", world_file.c_str());
  const sim::World world = sim::loadWorld(world_file);
  const sim::RayCaster caster(world.soup, 2);
  const sim::Lidar lidar(caster, sim::LidarParams{});
  const auto poses = lidarPoses(world, caster, size_t(stages.back()));
  std::fprintf(stderr, "%zu lidar poses\n", poses.size());

  WorldMap map(world, lidar.params().sensor.max_range_m, resolution);

  const core::Aabb bounds{world.bounds.min(), world.bounds.max()};
  planner::OccupancyGrid grid(bounds, resolution);

  planner::ExplorationParams ep;
  planner::CollisionParams cp;
  planner::GainParams gp;
  gp.depth_sensor.range = 8.0;  // config/planner.yaml gain.depth_range

  std::vector<StageReport> reports;
  std::vector<double> all_ms, all_cpu_ms;
  double load_start[3] = {0, 0, 0}, load_end[3] = {0, 0, 0};
  getloadavg(load_start, 3);
  size_t integrated = 0;
  for (int stage : stages) {
    const size_t want = std::min(size_t(stage), poses.size());
    for (; integrated < want; ++integrated) map.integrate(lidar.scan(poses[integrated], integrated, 0.0, 2));
    grid.assign(map.tree());
    auto fcl_tree = std::make_shared<const octomap::OcTree>(map.tree());
    const planner::FclValidator validator(fcl_tree, cp.robot_size, cp.margin);

    StageReport rep;
    rep.scans = int(integrated);
    rep.free_cells = grid.count(planner::Cell::kFree);
    rep.occupied_cells = grid.count(planner::Cell::kOccupied);
    rep.unknown_cells = grid.count(planner::Cell::kUnknown);

    // Robot positions: the scan origins, then free positions sampled around them (checked with
    // unknown space blocked, i.e. no clear radius).
    std::vector<core::Vec3> robots;
    std::vector<double> robot_yaws;
    {
      planner::CollisionChecker strict(grid, cp);
      strict.prepare(bounds, core::Vec3::Constant(1e6));
      for (size_t k = 0; k < integrated && int(robots.size()) < positions_per_stage; ++k) {
        if (!strict.pointFree(poses[k].translation())) {
          rep.origins_in_collision++;
          continue;
        }
        robots.push_back(poses[k].translation());
        robot_yaws.push_back(std::atan2(poses[k].linear()(1, 0), poses[k].linear()(0, 0)));
      }
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (int attempt = 0; attempt < 20000 && int(robots.size()) < positions_per_stage; ++attempt) {
        const core::Vec3 base = poses[size_t(attempt) % integrated].translation();
        const core::Vec3 p = base + core::Vec3(6 * u(rng), 6 * u(rng), 2 * u(rng));
        if (!bounds.contains(p) || p.z() < 0.8 || !strict.pointFree(p)) continue;
        robots.push_back(p);
        robot_yaws.push_back(M_PI * u(rng));
      }
    }
    rep.positions = int(robots.size());
    std::fprintf(stderr, "stage %d scans: free %llu occupied %llu unknown %llu cells, %zu robot positions\n", rep.scans,
                 (unsigned long long)rep.free_cells, (unsigned long long)rep.occupied_cells,
                 (unsigned long long)rep.unknown_cells, robots.size());

    planner::ExplorationPlanner planner(ep, cp, gp, planner::GainKind::kVolumetric);
    for (int it = 0; it < iterations + 1; ++it) {
      const size_t r = size_t(it) % robots.size();
      planner::ExplorationRequest req;
      req.position = robots[r];
      req.yaw = robot_yaws[r];
      const double c0 = cpuMs();
      const auto t0 = Clock::now();
      const auto res = planner.plan(grid, req, &validator);
      const double ms = msSince(t0);
      const double cpu = cpuMs() - c0;
      if (it == 0) {  // builds the gain evaluator (per-grid buffers): reported apart, not in the stats
        rep.first_call_ms = ms;
        continue;
      }
      rep.ms.push_back(ms);
      rep.cpu_ms.push_back(cpu);
      all_ms.push_back(ms);
      all_cpu_ms.push_back(cpu);
      rep.compute_ms.push_back(res.compute_s * 1e3);
      rep.vertices.push_back(res.local_vertices);
      rep.frontiers.push_back(res.frontiers);
      rep.outcomes[outcomeName(res.outcome)]++;
      if (!res.reason.empty()) rep.reasons[res.reason]++;
      rep.global += res.global;
      rep.homing += res.homing;
      std::fprintf(stderr, "  it %2d pos %zu: %.1f ms, %s%s, %d vertices, %d frontiers%s%s\n", it, r, ms,
                   outcomeName(res.outcome), res.global ? " (global)" : "", res.local_vertices, res.frontiers,
                   res.reason.empty() ? "" : ": ", res.reason.c_str());
      if (res.outcome == planner::PlanOutcome::kFound && !res.path.points.empty()) {
        const auto t1 = Clock::now();
        const bool ok = validator.pathFree(res.path.points, cp.step);
        rep.fcl_path_ms.push_back(msSince(t1));
        if (!ok) rep.fcl_failed_after++;
      }
    }

    // Phases from outside, per robot position, as plan() runs them: the collision mask of the
    // local box, the local RRG (the planner's own sampling), the gain of its vertices.
    planner::GainEvaluator evaluator(grid, gp);
    for (size_t r = 0; r < robots.size(); ++r) {
      for (int rep_i = 0; rep_i < 3; ++rep_i) {
        planner::CollisionChecker checker(grid, cp);
        const core::Vec3 margin = core::Vec3::Constant(ep.edge_max);
        auto t0 = Clock::now();
        checker.prepare({robots[r] - ep.local_half_extent - margin, robots[r] + ep.local_half_extent + margin}, robots[r]);
        rep.prepare_ms.push_back(msSince(t0));
        std::mt19937_64 rng(11 + r * 7 + rep_i);
        t0 = Clock::now();
        const planner::Graph local = planner::sampleLocalGraph(checker, robots[r], bounds, ep, rng);
        const auto sp = planner::dijkstra(local, 0);
        rep.graph_ms.push_back(msSince(t0));
        rep.phase_vertices.push_back(local.size());
        std::vector<core::Vec3> ps;
        std::vector<double> ys;
        for (int v = 0; v < local.size(); ++v) {
          ps.push_back(local.position(v));
          const int parent = sp.parent[v];
          const core::Vec3 dv = parent < 0 ? core::Vec3::Zero() : core::Vec3(local.position(v) - local.position(parent));
          ys.push_back(dv.head<2>().norm() > 1e-6 ? std::atan2(dv.y(), dv.x()) : robot_yaws[r]);
        }
        const double c0 = cpuMs();
        t0 = Clock::now();
        const auto gains = evaluator.evaluate(ps, ys, planner::GainKind::kVolumetric);
        rep.gain_ms.push_back(msSince(t0));
        rep.gain_cpu_ms.push_back(cpuMs() - c0);
        // The reference: every ray cast on its own from the exact pose.
        t0 = Clock::now();
        const auto by_rays = evaluator.evaluate(ps, ys, planner::GainKind::kVolumetric, planner::GainMethod::kRays);
        rep.gain_rays_ms.push_back(msSince(t0));
        double sum_tree = 0, sum_rays = 0;
        for (size_t v = 0; v < gains.size(); ++v) sum_tree += gains[v], sum_rays += by_rays[v];
        if (sum_rays > 0) rep.gain_tree_to_rays.push_back(sum_tree / sum_rays);
      }
    }
    std::fprintf(stderr,
                 "stage %d: median %.1f ms (cpu %.1f), p90 %.1f ms; phases: mask %.1f, graph %.1f, gain %.1f ms "
                 "(every ray on its own %.1f ms)\n",
                 rep.scans, median(rep.ms), median(rep.cpu_ms), quantile(rep.ms, 0.9), median(rep.prepare_ms),
                 median(rep.graph_ms), median(rep.gain_ms), median(rep.gain_rays_ms));
    reports.push_back(std::move(rep));
  }

  // Numbers to the 2 decimals the old fixed-point output printed.
  const auto ms2 = [](double v) { return rounded(v, 2); };
  Json js;
  js["bench"] = "exploration";
  js["world"] = world_file;
  js["resolution_m"] = ms2(resolution);
  js["lidar_poses"] = poses.size();
  js["iterations_per_stage"] = iterations;
  js["gain_threads"] = 2;
  js["depth_range_m"] = ms2(gp.depth_sensor.range);
  js["collision_margin_m"] = ms2(cp.margin);
  js["fcl_validation"] = true;
  Json stage_rows = Json::array();
  for (const auto& r : reports) {
    Json row;
    row["scans"] = r.scans;
    row["robot_positions"] = r.positions;
    row["free_cells"] = r.free_cells;
    row["occupied_cells"] = r.occupied_cells;
    row["unknown_cells"] = r.unknown_cells;
    row["iterations"] = r.ms.size();
    row["robot_scan_origins_in_collision_skipped"] = r.origins_in_collision;
    row["median_ms"] = ms2(median(r.ms));
    row["p90_ms"] = ms2(quantile(r.ms, 0.9));
    row["cpu_median_ms"] = ms2(median(r.cpu_ms));
    row["max_ms"] = ms2(quantile(r.ms, 1.0));
    row["first_call_ms"] = ms2(r.first_call_ms);
    row["vertices_median"] = ms2(median(r.vertices));
    row["frontiers_median"] = ms2(median(r.frontiers));
    row["global_iterations"] = r.global;
    row["homing_iterations"] = r.homing;
    row["outcomes"] = Json::object();
    for (const auto& [k, v] : r.outcomes) row["outcomes"][k] = v;
    row["reasons"] = Json::object();
    for (const auto& [k, v] : r.reasons) row["reasons"][k] = v;
    row["phase_collision_mask_median_ms"] = ms2(median(r.prepare_ms));
    row["phase_local_graph_median_ms"] = ms2(median(r.graph_ms));
    row["phase_local_graph_vertices_median"] = ms2(median(r.phase_vertices));
    row["phase_gain_median_ms"] = ms2(median(r.gain_ms));
    row["phase_gain_cpu_median_ms"] = ms2(median(r.gain_cpu_ms));
    row["phase_gain_every_ray_median_ms"] = ms2(median(r.gain_rays_ms));
    row["gain_ray_tree_over_every_ray_median"] = rounded(median(r.gain_tree_to_rays), 4);
    row["phase_fcl_path_check_median_ms"] = ms2(median(r.fcl_path_ms));
    row["fcl_rejected_returned_paths"] = r.fcl_failed_after;
    stage_rows.push_back(std::move(row));
  }
  js["stages"] = std::move(stage_rows);
  const double overall = median(all_ms);
  getloadavg(load_end, 3);
  js["median_ms"] = ms2(overall);
  js["p90_ms"] = ms2(quantile(all_ms, 0.9));
  js["cpu_median_ms"] = ms2(median(all_cpu_ms));
  js["load_average_1min_start"] = ms2(load_start[0]);
  js["load_average_1min_end"] = ms2(load_end[0]);
  js["cores"] = std::thread::hardware_concurrency();
  js["paper_median_ms"] = 648;
  js["paper_cpu"] = "i9-10885H";
  js["target_median_ms"] = 40;  // issue #16: within a 10 Hz lidar period with room for the rest
  js["meets_target"] = overall <= 40;
  printJson(js);
  return 0;
}
