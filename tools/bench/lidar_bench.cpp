// Lidar benchmark: full 64 x 1024 scans in the default world from several poses, with one thread
// and with all threads. Prints one JSON object on stdout, progress on stderr.
//
//   swap_bench_lidar [--world PATH] [--repeats N] [--json]
#include "bench/bench_support.hpp"
#include "sim/lidar.hpp"
#include "sim/world.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace {

using swap::bench::median;
using swap::bench::threadCpuMs;
double percentile(const std::vector<double>& v, double p) { return swap::bench::quantile(v, p); }

}  // namespace

int main(int argc, char** argv) {
  using namespace swap::sim;
  std::string world_path = swap::bench::defaultWorldFile();
  int repeats = 20;
  CLI::App app{"Lidar benchmark: full 64 x 1024 scans in a world from several poses, one thread and all threads."};
  swap::bench::addCommonOptions(app);
  swap::bench::addWorldOption(app, world_path);
  app.add_option("--repeats", repeats, "scans per pose and thread count")->check(swap::bench::atLeast(1));
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  try {
    std::cerr << "loading " << world_path << "\n";
    const auto t_load = std::chrono::steady_clock::now();
    const World world = loadWorld(world_path);
    const RayCaster caster(world.soup);
    const double build_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_load).count();
    LidarParams params;
    params.sensor.noise.sigma_m = 0.01;
    const Lidar lidar(caster, params);

    // Poses spread over the free space of the exploration volume, at flying heights.
    std::vector<Pose4> poses = {world.start};
    const Eigen::Vector3d lo = world.bounds.min(), hi = world.bounds.max();
    for (double fx : {0.2, 0.5, 0.8})
      for (double fy : {0.25, 0.75}) {
        const Pose4 p{lo.x() + fx * (hi.x() - lo.x()), lo.y() + fy * (hi.y() - lo.y()), lo.z() + 0.15 * (hi.z() - lo.z()),
                      fx};
        poses.push_back(p);
      }
    const int all_threads = caster.threads();
    std::vector<double> single_ms, multi_ms, single_cpu_ms;
    size_t returns = 0, rays = 0;
    uint64_t seq = 0;
    for (int threads : {1, all_threads}) {
      auto& out = threads == 1 ? single_ms : multi_ms;
      for (int r = 0; r < repeats; ++r)
        for (const auto& p : poses) {
          const auto t0 = std::chrono::steady_clock::now();
          const double cpu0 = threadCpuMs();
          const SegmentedScan s = lidar.scan(p.toIsometry(), seq++, 0.0, threads);
          // With one thread the scan runs on this thread, so its CPU time is immune to other load.
          if (threads == 1) single_cpu_ms.push_back(threadCpuMs() - cpu0);
          out.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
          returns += s.returnCount();
          rays += s.size();
        }
      std::cerr << threads << " thread(s): median " << median(out) << " ms per scan\n";
    }
    const double n = static_cast<double>(lidar.rayCount());
    const double single_rays_per_s = n / (median(single_ms) / 1e3);
    const double multi_rays_per_s = n / (median(multi_ms) / 1e3);
    // Numbers to the 6 significant digits the default ostream format printed.
    using swap::bench::significant;
    swap::bench::Json out;
    out["benchmark"] = "lidar";
    out["world"] = world_path;
    out["triangles"] = world.soup.size();
    out["bvh_build_ms"] = significant(build_ms, 6);
    out["rays_per_scan"] = lidar.rayCount();
    out["poses"] = poses.size();
    out["repeats"] = repeats;
    out["threads"] = all_threads;
    out["return_share"] = significant(static_cast<double>(returns) / static_cast<double>(rays), 6);
    out["single_thread_median_ms"] = significant(median(single_ms), 6);
    out["single_thread_p99_ms"] = significant(percentile(single_ms, 0.99), 6);
    out["single_thread_cpu_median_ms"] = significant(median(single_cpu_ms), 6);
    out["all_threads_median_ms"] = significant(median(multi_ms), 6);
    out["all_threads_p99_ms"] = significant(percentile(multi_ms, 0.99), 6);
    out["single_thread_rays_per_s"] = significant(single_rays_per_s, 6);
    out["all_threads_rays_per_s"] = significant(multi_rays_per_s, 6);
    out["all_threads_rays_per_s_per_thread"] = significant(multi_rays_per_s / all_threads, 6);
    swap::bench::printJson(out);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "swap_bench_lidar: " << e.what() << "\n";
    return 2;
  }
}
