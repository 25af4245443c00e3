// Benchmark: stock OcTree::insertPointCloud versus swap's Integrator on the same scan sequence,
// each into its own fresh tree in the same order. Prints one JSON object on stdout.
//
//   swap_bench_mapping [--scans N] [--threads T] [--seed S] [--world W [--sensor NAME] | --synthetic]
//                      [--path survey|flight] [--heap-reserve-mb MB] [--block-pool B] [--json]
//
// Scans come from the simulator's lidar (64 x 1024, 360 x 90 deg, 50 m) in the default world:
// on the survey path (poses far apart, mostly new space in every scan: the worst case) or on a
// 10 Hz flight at 2 m/s (overlapping scans, as the service meets them in a mission); --synthetic
// uses the analytic scene of synthetic_scene.hpp instead.
// Besides the exact integrator, the discretized variant the service runs by default is timed.
#include "bench/bench_support.hpp"
#include "mapping/cloud_filter.hpp"
#include "mapping/integrator.hpp"
#include "core/block_pool.hpp"
#include "core/file.hpp"
#include "core/heap.hpp"
#include "core/temp_dir.hpp"
#include "map/map_codec.hpp"
#include "mapping/synthetic_scene.hpp"
#include "sim/lidar.hpp"
#include "sim/ray_caster.hpp"
#include "sim/world.hpp"

#include <octomap/OcTree.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace swap::mapping;
using namespace swap::map;
using swap::bench::Clock;
using swap::bench::median;
using swap::bench::msSince;
using swap::bench::Json;

std::unique_ptr<ScanSource> makeSource(size_t scans, uint32_t seed, const std::string& world, bool flight,
                                       const std::string& sensor) {
  if (world.empty()) return SyntheticLidarSource::plantPath(scans, seed);
  using Path = swap::bench::SimLidarSource::Path;
  return std::make_unique<swap::bench::SimLidarSource>(world, scans, flight ? Path::kFlight : Path::kSurvey,
                                                       swap::sensor::loadRangeSensor(sensor));
}

/// A variant's run in its own process: its series and its maps (saved by name).
struct ChildResult {
  Json series;
  std::map<std::string, std::unique_ptr<octomap::OcTree>> trees;
};
using SaveTree = std::function<void(const octomap::OcTree&, const std::string&)>;
using Series = std::map<std::string, std::vector<double>>;

/// Keeps one scan's time and integrator phases in `v` and prints them (stderr) under `label`.
void addScan(Series& v, const char* label, double ms, const IntegrationResult& r) {
  v["ms"].push_back(ms);
  v["cast_ms"].push_back(r.cast_ms);
  v["sort_ms"].push_back(r.sort_ms);
  v["update_ms"].push_back(r.update_ms);
  v["updates"].push_back(double(r.free_updates + r.occupied_updates));
  std::fprintf(stderr, "%s scan %zu: %.1f ms (cast %.1f sort %.1f update %.1f, %zu updates)\n", label,
               v["ms"].size() - 1, ms, r.cast_ms, r.sort_ms, r.update_ms, r.free_updates + r.occupied_updates);
}

/// Runs one variant over all scans in a child process, so that each integrates on its own heap
/// as a service does: stock frees millions of hash-set nodes per scan, and in one process
/// whoever runs after it pays for that fragmentation. The child hands its series (JSON) and maps
/// (.ot) back through `dir`.
/// Before it starts, untimed, the child serves small blocks from the block pool if asked to and
/// reserves `reserve.mb` MiB of heap for its tree (core::reserveTreeHeap: in the pool, or over
/// the arenas of its `reserve.threads` threads), as the mapping service does.
struct HeapReserve {
  size_t mb = 0;
  unsigned threads = 1;
  bool block_pool = true;
};
template <class Run>
ChildResult runInChild(const std::string& dir, const std::string& name, HeapReserve reserve, Run&& run) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    int code = 0;
    try {
      if (reserve.block_pool) swap::core::enableBlockPool();
      swap::core::reserveTreeHeap(reserve.mb << 20, reserve.threads);
      Json series;
      std::vector<std::string> saved;
      run(series, [&](const octomap::OcTree& tree, const std::string& tree_name) {
        saveAtomically(tree, dir + "/" + name + "." + tree_name + ".ot");
        saved.push_back(tree_name);
      });
      series["__trees"] = saved;
      swap::core::writeFileAtomically(dir + "/" + name + ".json", series.dump());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
      code = 1;
    }
    std::_Exit(code);  // the parent owns stdout; skip freeing the child's maps
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("the " + name + " run failed");
  ChildResult result;
  std::ifstream in(dir + "/" + name + ".json");
  result.series = Json::parse(in);
  for (const std::string& tree_name : result.series.at("__trees").get<std::vector<std::string>>()) {
    result.trees[tree_name] = load(dir + "/" + name + "." + tree_name + ".ot");
  }
  return result;
}
}  // namespace

int runBench(int argc, char** argv) {
  size_t scans = 8;
  unsigned threads = 2;
  uint32_t seed = 1;
  const double resolution = 0.2;
  std::string world = swap::bench::defaultWorldFile();
  bool synthetic = false;
  int64_t heap_reserve_mb = -1;
  bool block_pool = true;
  CLI::App app{"Mapping benchmark: stock OcTree::insertPointCloud versus swap's Integrator on the same scans."};
  swap::bench::addCommonOptions(app);
  app.add_option("--scans", scans, "scans in the sequence")->check(swap::bench::atLeast(1));
  app.add_option("--threads", threads, "integrator threads")->check(swap::bench::atLeast(1));
  app.add_option("--seed", seed, "seed of the synthetic scene")
      ->check(CLI::Range(uint32_t{1}, std::numeric_limits<uint32_t>::max(), ">= 1"));
  app.add_option("--heap-reserve-mb", heap_reserve_mb,
                 "MiB of heap each run (stock's too) reserves before its first scan, as the mapping service's "
                 "heap_reserve_mb: -1 = the service's default for the run's bounds (the whole key space: "
                 "1 GiB), 0 = none")
      ->check(CLI::Range(int64_t{-1}, int64_t{1} << 20));
  app.add_option("--block-pool", block_pool,
                 "swap's runs take their small blocks from the block pool, as the mapping service's block_pool "
                 "(core/block_pool.hpp); false = malloc. Stock always runs on malloc");
  CLI::Option* world_option = swap::bench::addWorldOption(app, world);
  std::string path = "survey";
  CLI::Option* synthetic_option =
      app.add_flag("--synthetic", synthetic, "scans of the analytic scene of synthetic_scene.hpp instead of a world")
          ->excludes(world_option);
  app.add_option("--path", path, "lidar poses in the world: survey (far apart, new space) or flight (10 Hz at 2 m/s)")
      ->check(CLI::IsMember({"survey", "flight"}))
      ->excludes(synthetic_option);
  std::string sensor;
  app.add_option("--sensor", sensor,
                 "the simulated range sensor in the world: a preset (os0-128, vlp-16, d455, ...) "
                 "or a file; default: sensor.yaml, the paper's 64 x 1024 lidar")
      ->excludes(synthetic_option);
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  if (synthetic) world.clear();

  std::unique_ptr<ScanSource> source = makeSource(scans, seed, world, path == "flight", sensor);
  const double max_range = source->maxRangeM();
  std::fprintf(stderr, "generating %zu scans from %s...\n", scans, source->name().c_str());
  std::vector<RawCloud> clouds;
  for (size_t i = 0; i < source->scanCount(); ++i) clouds.push_back(source->scan(i));

  FilterParams bounded_params;
  bounded_params.bounds = source->bounds();
  bounded_params.max_range_m = max_range;
  FilterParams unbounded_params = bounded_params;
  const float extent = float(resolution * 32768.0 * 0.999);
  unbounded_params.bounds = Bounds{octomap::point3d(-extent, -extent, -extent), octomap::point3d(extent, extent, extent)};
  const CloudFilter bounded_filter(bounded_params);
  const CloudFilter unbounded_filter(unbounded_params);
  const auto reserveMb = [&](const Bounds& bounds) {
    return heap_reserve_mb >= 0 ? size_t(heap_reserve_mb) : heapReserveFor(bounds, resolution) >> 20;
  };
  const size_t bounded_reserve_mb = reserveMb(bounded_params.bounds);
  const size_t unbounded_reserve_mb = reserveMb(unbounded_params.bounds);
  IntegratorParams iparams;
  iparams.num_threads = threads;
  const HeapReserve bounded_heap{bounded_reserve_mb, threads, block_pool};
  const swap::core::TempDir temp("swap_bench_mapping");
  const std::string& dir = temp.path();

  // Stock as it ships, on malloc: on the block pool it took 5 % longer (its hash sets' nodes churn).
  const ChildResult stock_run =
      runInChild(dir, "stock", {unbounded_reserve_mb, 1, /*block_pool=*/false}, [&](Json& series, const SaveTree& save) {
        octomap::OcTree stock(resolution);
        std::vector<double> ms;
        for (const RawCloud& raw : clouds) {
          octomap::Pointcloud pc;
          pc.reserve(raw.points.size());
          for (const auto& p : raw.points) pc.push_back(p);
          const auto t0 = Clock::now();
          stock.insertPointCloud(pc, raw.origin, max_range, false, false);
          ms.push_back(msSince(t0));
          std::fprintf(stderr, "stock scan %zu: %.1f ms\n", ms.size() - 1, ms.back());
        }
        series["ms"] = ms;
        save(stock, "");
      });

  // The service's path: filter, integrate, encode the delta; a replica decodes and applies it.
  const ChildResult swap_run =
      runInChild(dir, "swap", bounded_heap, [&](Json& series, const SaveTree& save) {
        octomap::OcTree bounded(resolution);
        octomap::OcTree replica(resolution);
        Integrator integrator(bounded, bounded_params.bounds, iparams);
        Series v;
        for (size_t i = 0; i < clouds.size(); ++i) {
          auto t0 = Clock::now();
          ValidatedCloud cloud;
          const FilterReport report = bounded_filter.filter(clouds[i], cloud);
          const IntegrationResult result = integrator.integrate(cloud);
          addScan(v, "swap", msSince(t0), result);
          if (!report.accepted()) std::fprintf(stderr, "scan %zu rejected: %s\n", i, toString(report.verdict));
          v["changed"].push_back(double(result.changed.size()));
          t0 = Clock::now();
          const std::vector<uint8_t> wire =
              encodeDelta(deltaFromChanges(result.changed, resolution), DeltaEncoding::kLogOdds);
          v["delta_encode_ms"].push_back(msSince(t0));
          v["delta_bytes"].push_back(double(wire.size()));
          t0 = Clock::now();
          applyDelta(replica, decodeDelta(wire));
          v["delta_apply_ms"].push_back(msSince(t0));
          // What the node's snapshot publication pays (map::serializeTree), every snapshot_period_s.
          t0 = Clock::now();
          v["snapshot_bytes"].push_back(double(writeSnapshot(bounded, SnapshotFormat::kFull).size()));
          v["snapshot_ms"].push_back(msSince(t0));
        }
        for (const auto& [key, values] : v) series[key] = values;
        const MapStatistics& stats = integrator.statistics();
        series["statistics_consistent"] = computeStatistics(bounded, integrator.keyBox()) == stats;
        series["free_volume_m3"] = stats.freeVolumeM3();
        series["occupied_volume_m3"] = stats.occupiedVolumeM3();
        series["unknown_volume_m3"] = stats.unknownVolumeM3();
        save(bounded, "");
        save(replica, "replica");
      });

  const ChildResult discretized_run =
      runInChild(dir, "discretized", bounded_heap, [&](Json& series, const SaveTree& save) {
        octomap::OcTree discretized(resolution);
        Integrator integrator(discretized, bounded_params.bounds, iparams);
        std::vector<double> ms;
        for (const RawCloud& raw : clouds) {
          const auto t0 = Clock::now();
          ValidatedCloud cloud;
          bounded_filter.filter(raw, cloud);
          discretizeEndpoints(cloud, discretized);
          integrator.integrate(cloud);
          ms.push_back(msSince(t0));
        }
        series["ms"] = ms;
        save(discretized, "");
      });

  // The scans through a filter into a new tree of their own, with other integrator settings.
  const auto integrateRun = [&](const char* name, const CloudFilter& filter, const auto& region,
                                const IntegratorParams& params, size_t reserve_mb) {
    const HeapReserve heap{reserve_mb, params.num_threads, block_pool};
    return runInChild(dir, name, heap, [&](Json& series, const SaveTree& save) {
      octomap::OcTree tree(resolution);
      Integrator integrator(tree, region, params);
      Series v;
      for (const RawCloud& raw : clouds) {
        const auto t0 = Clock::now();
        ValidatedCloud cloud;
        filter.filter(raw, cloud);
        const IntegrationResult result = integrator.integrate(cloud);
        addScan(v, name, msSince(t0), result);
      }
      for (const auto& [key, values] : v) series[key] = values;
      save(tree, "");
    });
  };
  // The same job one ray at a time (IntegratorParams::four_wide_cast off), for the cast's speedup.
  IntegratorParams one_wide_params = iparams;
  one_wide_params.four_wide_cast = false;
  const ChildResult one_wide_run =
      integrateRun("one_wide", bounded_filter, bounded_params.bounds, one_wide_params, bounded_reserve_mb);
  const ChildResult unbounded_run =
      integrateRun("unbounded", unbounded_filter, fullKeyBox(), iparams, unbounded_reserve_mb);

  const octomap::OcTree& stock = *stock_run.trees.at("");
  const octomap::OcTree& bounded = *swap_run.trees.at("");
  const octomap::OcTree& replica = *swap_run.trees.at("replica");
  const octomap::OcTree& discretized = *discretized_run.trees.at("");
  const octomap::OcTree& unbounded = *unbounded_run.trees.at("");
  const octomap::OcTree& one_wide = *one_wide_run.trees.at("");
  const auto series = [](const ChildResult& run, const char* key) { return run.series.at(key).get<std::vector<double>>(); };
  const KeyBox box = keyBoxOf(bounded, bounded_params.bounds);
  const MapComparison in_bounds = compareMaps(stock, bounded, box);
  const MapComparison everywhere = compareMaps(stock, unbounded);
  const MapComparison discretized_cmp = compareMaps(stock, discretized, box);
  const MapComparison stock_all = compareMaps(stock, stock);
  const MapComparison replica_cmp = compareMaps(bounded, replica);

  const double stock_med = median(series(stock_run, "ms"));
  const double swap_med = median(series(swap_run, "ms"));
  const double swap_u_med = median(series(unbounded_run, "ms"));
  const double discretized_med = median(series(discretized_run, "ms"));
  using swap::bench::rounded;
  Json out;
  out["bench"] = "mapping";
  out["scan_source"] = source->name();
  out["path"] = synthetic ? "synthetic" : path;
  out["scans"] = clouds.size();
  out["points_per_scan"] = clouds.empty() ? 0 : clouds.back().points.size();
  out["resolution_m"] = rounded(resolution, 3);
  out["max_range_m"] = rounded(max_range, 1);
  out["threads"] = threads;
  out["heap"] = swap::core::hugePageHeapStatus();
  out["heap_reserve_mb_bounded"] = bounded_reserve_mb;  // each run's, stock's as the unbounded one's
  out["heap_reserve_mb_unbounded"] = unbounded_reserve_mb;
  out["block_pool"] = block_pool;
  out["stock_median_ms"] = rounded(stock_med, 2);
  out["swap_median_ms"] = rounded(swap_med, 2);
  out["speedup"] = rounded(swap_med > 0 ? stock_med / swap_med : 0.0, 2);
  out["agreement"] = rounded(in_bounds.agreement(), 6);
  out["swap_unbounded_median_ms"] = rounded(swap_u_med, 2);
  out["speedup_unbounded"] = rounded(swap_u_med > 0 ? stock_med / swap_u_med : 0.0, 2);
  out["agreement_unbounded"] = rounded(everywhere.agreement(), 6);
  out["swap_cast_median_ms"] = rounded(median(series(swap_run, "cast_ms")), 2);
  out["swap_sort_median_ms"] = rounded(median(series(swap_run, "sort_ms")), 2);
  out["swap_update_median_ms"] = rounded(median(series(swap_run, "update_ms")), 2);
  out["swap_one_wide_median_ms"] = rounded(median(series(one_wide_run, "ms")), 2);
  out["swap_one_wide_cast_median_ms"] = rounded(median(series(one_wide_run, "cast_ms")), 2);
  out["one_wide_same_map"] = bounded == one_wide;
  out["swap_unbounded_cast_median_ms"] = rounded(median(series(unbounded_run, "cast_ms")), 2);
  out["swap_unbounded_sort_median_ms"] = rounded(median(series(unbounded_run, "sort_ms")), 2);
  out["swap_unbounded_update_median_ms"] = rounded(median(series(unbounded_run, "update_ms")), 2);
  out["updates_per_scan_median"] = rounded(median(series(swap_run, "updates")), 0);
  out["changed_voxels_per_scan_median"] = rounded(median(series(swap_run, "changed")), 0);
  out["known_voxels_in_bounds"] = static_cast<unsigned long long>(in_bounds.unionKnown());
  out["disagreeing_voxels_in_bounds"] = static_cast<unsigned long long>(in_bounds.unionKnown() - in_bounds.agreeing());
  out["stock_known_voxels_total"] = static_cast<unsigned long long>(stock_all.unionKnown());
  out["statistics_consistent"] = swap_run.series.at("statistics_consistent");
  out["free_volume_m3"] = rounded(swap_run.series.at("free_volume_m3").get<double>(), 1);
  out["occupied_volume_m3"] = rounded(swap_run.series.at("occupied_volume_m3").get<double>(), 1);
  out["unknown_volume_m3"] = rounded(swap_run.series.at("unknown_volume_m3").get<double>(), 1);
  out["delta_size_bytes_median"] = rounded(median(series(swap_run, "delta_bytes")), 0);
  out["delta_encode_median_ms"] = rounded(median(series(swap_run, "delta_encode_ms")), 2);
  out["delta_decode_apply_median_ms"] = rounded(median(series(swap_run, "delta_apply_ms")), 2);
  out["replica_agreement"] = rounded(replica_cmp.agreement(), 6);
  out["snapshot_encode_median_ms"] = rounded(median(series(swap_run, "snapshot_ms")), 2);
  out["snapshot_size_bytes_median"] = rounded(median(series(swap_run, "snapshot_bytes")), 0);
  out["swap_discretized_median_ms"] = rounded(discretized_med, 2);
  out["speedup_discretized"] = rounded(discretized_med > 0 ? stock_med / discretized_med : 0.0, 2);
  out["agreement_discretized"] = rounded(discretized_cmp.agreement(), 6);
  out["target_median_ms"] = 50;
  out["target_speedup_unbounded"] = 25;
  out["target_agreement"] = 0.995;
  swap::bench::printJson(out);
  return 0;
}

int main(int argc, char** argv) {
  swap::core::useHugePageHeap(argv);  // as the mapping service runs (core/heap.hpp)
  try {
    return runBench(argc, argv);
  } catch (const std::exception& e) {  // unwinds, so the temporary directory goes too
    std::fprintf(stderr, "swap_bench_mapping: %s\n", e.what());
    return 1;
  }
}
