// Benchmark: stock OcTree::insertPointCloud versus swap's Integrator on the same scan sequence,
// each into its own fresh tree in the same order. Prints one JSON object on stdout.
//
//   swap_bench_mapping [--scans N] [--threads T] [--seed S] [--world W | --synthetic] [--json]
//
// Scans come from the simulator's lidar (64 x 1024, 360 x 90 deg, 50 m) in the default world
// along a path through it; --synthetic uses the analytic scene of synthetic_scene.hpp instead.
// Besides the exact integrator, the discretized variant the service runs by default is timed.
#include "bench/bench_support.hpp"
#include "mapping/cloud_filter.hpp"
#include "mapping/integrator.hpp"
#include "map/map_codec.hpp"
#include "mapping/synthetic_scene.hpp"
#include "sim/lidar.hpp"
#include "sim/ray_caster.hpp"
#include "sim/world.hpp"

#include <octomap/OcTree.h>

#include <malloc.h>

#include <algorithm>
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

std::unique_ptr<ScanSource> makeSource(size_t scans, uint32_t seed, const std::string& world) {
  if (world.empty()) return SyntheticLidarSource::plantPath(scans, seed);
  return std::make_unique<swap::bench::SimLidarSource>(world, scans);
}

}  // namespace

int main(int argc, char** argv) {
  size_t scans = 8;
  unsigned threads = 2;
  uint32_t seed = 1;
  const double resolution = 0.2;
  std::string world = swap::bench::defaultWorldFile();
  bool synthetic = false;
  CLI::App app{"Mapping benchmark: stock OcTree::insertPointCloud versus swap's Integrator on the same scans."};
  swap::bench::addCommonOptions(app);
  app.add_option("--scans", scans, "scans in the sequence")->check(swap::bench::atLeast(1));
  app.add_option("--threads", threads, "integrator threads")->check(swap::bench::atLeast(1));
  app.add_option("--seed", seed, "seed of the synthetic scene")
      ->check(CLI::Range(uint32_t{1}, std::numeric_limits<uint32_t>::max(), ">= 1"));
  CLI::Option* world_option = swap::bench::addWorldOption(app, world);
  app.add_flag("--synthetic", synthetic, "scans of the analytic scene of synthetic_scene.hpp instead of a world")
      ->excludes(world_option);
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  if (synthetic) world.clear();

  std::unique_ptr<ScanSource> source = makeSource(scans, seed, world);
  const double max_range = source->maxRangeM();
  std::fprintf(stderr, "generating %zu scans from %s...\n", scans, source->name().c_str());
  std::vector<RawCloud> clouds;
  for (size_t i = 0; i < source->scanCount(); ++i) clouds.push_back(source->scan(i));

  octomap::OcTree stock(resolution);
  octomap::OcTree bounded(resolution);
  octomap::OcTree unbounded(resolution);
  octomap::OcTree discretized(resolution);

  FilterParams bounded_params;
  bounded_params.bounds = source->bounds();
  bounded_params.max_range_m = max_range;
  FilterParams unbounded_params = bounded_params;
  const float extent = float(resolution * 32768.0 * 0.999);
  unbounded_params.bounds = Bounds{octomap::point3d(-extent, -extent, -extent), octomap::point3d(extent, extent, extent)};
  const CloudFilter bounded_filter(bounded_params);
  const CloudFilter unbounded_filter(unbounded_params);
  IntegratorParams iparams;
  iparams.num_threads = threads;
  Integrator bounded_integrator(bounded, bounded_params.bounds, iparams);
  Integrator unbounded_integrator(unbounded, fullKeyBox(), iparams);
  Integrator discretized_integrator(discretized, bounded_params.bounds, iparams);
  std::vector<double> discretized_ms;

  octomap::OcTree replica(resolution);
  std::vector<double> delta_bytes, delta_encode_ms, delta_apply_ms;
  std::vector<double> stock_ms, swap_ms, swap_unbounded_ms, cast_ms, sort_ms, update_ms, changed, updates;
  size_t points = 0;
  for (size_t i = 0; i < clouds.size(); ++i) {
    const RawCloud& raw = clouds[i];
    points = raw.points.size();

    octomap::Pointcloud pc;
    pc.reserve(raw.points.size());
    for (const auto& p : raw.points) pc.push_back(p);
    auto t0 = Clock::now();
    stock.insertPointCloud(pc, raw.origin, max_range, false, false);
    stock_ms.push_back(msSince(t0));
    // Stock frees millions of hash-set nodes on return; consolidate the heap now (untimed) so the
    // next allocation of whoever runs after it does not pay for that.
    malloc_trim(0);

    t0 = Clock::now();
    ValidatedCloud cloud;
    const FilterReport report = bounded_filter.filter(raw, cloud);
    const IntegrationResult result = bounded_integrator.integrate(cloud);
    swap_ms.push_back(msSince(t0));
    malloc_trim(0);
    if (!report.accepted()) std::fprintf(stderr, "scan %zu rejected: %s\n", i, toString(report.verdict));
    cast_ms.push_back(result.cast_ms);
    sort_ms.push_back(result.sort_ms);
    update_ms.push_back(result.update_ms);
    changed.push_back(double(result.changed.size()));
    updates.push_back(double(result.free_updates + result.occupied_updates));

    // What the DDS node publishes per scan, and what a subscriber pays to apply it.
    t0 = Clock::now();
    const std::vector<uint8_t> wire = encodeDelta(deltaFromChanges(result.changed, resolution), DeltaEncoding::kLogOdds);
    delta_encode_ms.push_back(msSince(t0));
    delta_bytes.push_back(double(wire.size()));
    t0 = Clock::now();
    applyDelta(replica, decodeDelta(wire));
    delta_apply_ms.push_back(msSince(t0));

    t0 = Clock::now();
    ValidatedCloud cloud_d;
    bounded_filter.filter(raw, cloud_d);
    discretizeEndpoints(cloud_d, discretized);
    discretized_integrator.integrate(cloud_d);
    discretized_ms.push_back(msSince(t0));
    malloc_trim(0);

    t0 = Clock::now();
    ValidatedCloud cloud_u;
    unbounded_filter.filter(raw, cloud_u);
    const IntegrationResult result_u = unbounded_integrator.integrate(cloud_u);
    swap_unbounded_ms.push_back(msSince(t0));
    malloc_trim(0);
    std::fprintf(stderr,
                 "scan %zu: stock %.1f ms, swap %.1f ms (cast %.1f sort %.1f update %.1f), unbounded %.1f ms (cast "
                 "%.1f sort %.1f update %.1f, %zu updates)\n",
                 i, stock_ms.back(), swap_ms.back(), result.cast_ms, result.sort_ms, result.update_ms,
                 swap_unbounded_ms.back(), result_u.cast_ms, result_u.sort_ms, result_u.update_ms,
                 result_u.free_updates + result_u.occupied_updates);
  }

  const KeyBox box = keyBoxOf(bounded, bounded_params.bounds);
  const MapComparison in_bounds = compareMaps(stock, bounded, box);
  const MapComparison everywhere = compareMaps(stock, unbounded);
  const MapComparison discretized_cmp = compareMaps(stock, discretized, box);
  const MapStatistics recount = computeStatistics(bounded, box);
  const bool stats_consistent = recount == bounded_integrator.statistics();
  const MapComparison stock_all = compareMaps(stock, stock);
  const MapComparison replica_cmp = compareMaps(bounded, replica);

  const double stock_med = median(stock_ms);
  const double swap_med = median(swap_ms);
  const double swap_u_med = median(swap_unbounded_ms);
  using swap::bench::rounded;
  const MapStatistics& stats = bounded_integrator.statistics();
  swap::bench::Json out;
  out["bench"] = "mapping";
  out["scan_source"] = source->name();
  out["scans"] = clouds.size();
  out["points_per_scan"] = points;
  out["resolution_m"] = rounded(resolution, 3);
  out["max_range_m"] = rounded(max_range, 1);
  out["threads"] = threads;
  out["stock_median_ms"] = rounded(stock_med, 2);
  out["swap_median_ms"] = rounded(swap_med, 2);
  out["speedup"] = rounded(swap_med > 0 ? stock_med / swap_med : 0.0, 2);
  out["agreement"] = rounded(in_bounds.agreement(), 6);
  out["swap_unbounded_median_ms"] = rounded(swap_u_med, 2);
  out["speedup_unbounded"] = rounded(swap_u_med > 0 ? stock_med / swap_u_med : 0.0, 2);
  out["agreement_unbounded"] = rounded(everywhere.agreement(), 6);
  out["swap_cast_median_ms"] = rounded(median(cast_ms), 2);
  out["swap_sort_median_ms"] = rounded(median(sort_ms), 2);
  out["swap_update_median_ms"] = rounded(median(update_ms), 2);
  out["updates_per_scan_median"] = rounded(median(updates), 0);
  out["changed_voxels_per_scan_median"] = rounded(median(changed), 0);
  out["known_voxels_in_bounds"] = static_cast<unsigned long long>(in_bounds.unionKnown());
  out["disagreeing_voxels_in_bounds"] = static_cast<unsigned long long>(in_bounds.unionKnown() - in_bounds.agreeing());
  out["stock_known_voxels_total"] = static_cast<unsigned long long>(stock_all.unionKnown());
  out["statistics_consistent"] = stats_consistent;
  out["free_volume_m3"] = rounded(stats.freeVolumeM3(), 1);
  out["occupied_volume_m3"] = rounded(stats.occupiedVolumeM3(), 1);
  out["unknown_volume_m3"] = rounded(stats.unknownVolumeM3(), 1);
  out["delta_size_bytes_median"] = rounded(median(delta_bytes), 0);
  out["delta_encode_median_ms"] = rounded(median(delta_encode_ms), 2);
  out["delta_decode_apply_median_ms"] = rounded(median(delta_apply_ms), 2);
  out["replica_agreement"] = rounded(replica_cmp.agreement(), 6);
  out["swap_discretized_median_ms"] = rounded(median(discretized_ms), 2);
  out["speedup_discretized"] = rounded(median(discretized_ms) > 0 ? stock_med / median(discretized_ms) : 0.0, 2);
  out["agreement_discretized"] = rounded(discretized_cmp.agreement(), 6);
  out["target_speedup"] = 10;
  out["target_agreement"] = 0.995;
  swap::bench::printJson(out);
  return 0;
}
