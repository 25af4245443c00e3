// Benchmark: time per semantic mesh update (subsample + AFSR + orientation + boundary/holes) and
// per camera-coverage view. Prints one JSON object on stdout, progress on stderr.
//
//   swap_bench_meshing [--json] [--repeats N] [--leaf M]
//
// Also the cloud journal's checksum (CRC-32 of a full 300k-point semantic record, as every
// checkpoint writes it) against zlib's crc32 in the same run.
//
// Paper reference (Table III): 0.024 s per mesh computation in simulation. "Typical" is the
// slower of the two 10k-raw-point semantics (a 3 m x 5 m vertical tank, a 2 m x 6 m vessel).
#include "bench/bench_support.hpp"
#include "core/crc32.hpp"
#include "meshing/semantic_mesher.hpp"
#include "meshing/test_shapes.hpp"

#include <time.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace swap::meshing;
using Clock = std::chrono::steady_clock;

// CPU time of this thread as well as wall time: on a shared, oversubscribed machine wall time
// mostly measures the neighbours; both are reported.
using swap::bench::threadCpuMs;
double percentile(const std::vector<double>& values, double q) { return swap::bench::quantile(values, q); }

// Sensor-like observation: each point carries the direction to the ring sensor most aligned with its normal.
OrientedCloud observe(const testing::ShapeSample& sample) {
  std::vector<Eigen::Vector3f> sensors;
  for (int k = 0; k < 8; ++k) {
    const float a = static_cast<float>(k) * static_cast<float>(M_PI) / 4.0f;
    sensors.push_back(sample.centre + Eigen::Vector3f(8.0f * std::cos(a), 8.0f * std::sin(a), 3.0f));
  }
  sensors.push_back(sample.centre + Eigen::Vector3f(0, 0, 10));
  OrientedCloud cloud;
  cloud.points = sample.points;
  for (std::size_t i = 0; i < sample.points.size(); ++i) {
    Eigen::Vector3f best = Eigen::Vector3f::UnitZ();
    float best_dot = -2.0f;
    for (const auto& s : sensors) {
      const Eigen::Vector3f d = (s - sample.points[i]).normalized();
      const float dot = d.dot(sample.normals[i]);
      if (dot > best_dot) {
        best_dot = dot;
        best = d;
      }
    }
    cloud.view_dirs.push_back(best);
  }
  return cloud;
}

struct Shape {
  std::string name;
  double area_m2;
  testing::ShapeSample (*make)(std::size_t n, unsigned seed);
};

}  // namespace

int main(int argc, char** argv) {
  int repeats = 15;
  float leaf = MeshingParams{}.leaf_m;
  CLI::App app{"Meshing benchmark: time per semantic mesh update and per camera-coverage view."};
  swap::bench::addCommonOptions(app);
  app.add_option("--repeats", repeats, "mesh builds per shape and size, coverage rings")->check(swap::bench::atLeast(1));
  app.add_option("--leaf", leaf, "voxel-grid leaf size [m] (MeshingParams.leaf_m)")->check(swap::bench::greaterThan(0));
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  MeshingParams params;
  params.leaf_m = leaf;
  try {
    validate(params);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }

  const float noise = 0.01f;  // ~1 cm lidar range noise
  const std::vector<Shape> shapes = {
      {"vertical_tank_r1.5_h5", 2 * M_PI * 1.5 * 5 + 2 * M_PI * 1.5 * 1.5,
       [](std::size_t n, unsigned seed) { return testing::sampleCylinder({0, 0, 0}, 1.5f, 5.0f, n, 0.01f, seed); }},
      {"horizontal_vessel_r1_l4", 2 * M_PI * 1.0 * 4 + 4 * M_PI,
       [](std::size_t n, unsigned seed) { return testing::sampleHorizontalVessel({0, 0, 2}, 1.0f, 4.0f, n, 0.01f, seed); }},
  };
  (void)noise;
  const std::size_t sizes[] = {2000, 10000, 50000};

  using swap::bench::Json;
  // Numbers to the 3 decimals the old std::fixed output printed.
  const auto ms3 = [](double v) { return swap::bench::rounded(v, 3); };
  Json cases = Json::array();
  std::vector<double> typical_medians;
  std::vector<double> typical_cpu_medians;
  Mesh coverage_mesh;
  for (const Shape& shape : shapes) {
    for (std::size_t n : sizes) {
      const OrientedCloud cloud = observe(shape.make(n, 7));
      std::vector<double> total, cpu, subsample, reconstruct, delaunay, topology;
      MeshBuild build;
      for (int r = 0; r < repeats; ++r) {
        const double cpu_start = threadCpuMs();
        build = buildMesh(cloud, params);
        cpu.push_back(threadCpuMs() - cpu_start);
        total.push_back(build.timings.total_ms);
        subsample.push_back(build.timings.subsample_ms);
        reconstruct.push_back(build.timings.reconstruct_ms);
        delaunay.push_back(build.timings.delaunay_ms);
        topology.push_back(build.timings.topology_ms);
      }
      const double median = percentile(total, 0.5);
      if (n == 10000) {
        typical_medians.push_back(median);
        typical_cpu_medians.push_back(percentile(cpu, 0.5));
      }
      if (n == 50000 && shape.name.rfind("vertical_tank", 0) == 0) coverage_mesh = build.mesh;
      std::cerr << shape.name << " " << n << " pts: " << build.subsampled_points << " subsampled, " << build.mesh.faces.size()
                << " faces, " << build.boundary.holes.size() << " holes, median " << median << " ms\n";
      Json row;
      row["shape"] = shape.name;
      row["surface_area_m2"] = ms3(shape.area_m2);
      row["raw_points"] = n;
      row["subsampled_points"] = build.subsampled_points;
      row["faces"] = build.mesh.faces.size();
      row["boundary_edges"] = build.boundary.boundary_edges.size();
      row["holes"] = build.boundary.holes.size();
      row["status"] = toString(build.status);
      row["median_ms"] = ms3(median);
      row["p90_ms"] = ms3(percentile(total, 0.9));
      row["cpu_median_ms"] = ms3(percentile(cpu, 0.5));
      row["subsample_median_ms"] = ms3(percentile(subsample, 0.5));
      row["delaunay_afsr_median_ms"] = ms3(percentile(reconstruct, 0.5));
      row["of_which_delaunay_median_ms"] = ms3(percentile(delaunay, 0.5));
      row["topology_median_ms"] = ms3(percentile(topology, 0.5));
      cases.push_back(std::move(row));
    }
  }

  // Camera coverage: views on a ring around the 50k-point tank mesh, 4 m from its axis.
  std::vector<double> view_ms, view_external_ms, occluder_build_ms;
  std::size_t inspected_total = 0;
  CoverageParams coverage_params;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    const MeshOccluder occluder(coverage_mesh);
    occluder_build_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    FaceCoverage coverage;
    // External occluder standing in for the map replica: a cheap always-clear callback.
    const CallbackOccluder external([](const Eigen::Vector3f&, const Eigen::Vector3f&) { return false; });
    for (int k = 0; k < 8; ++k) {
      const float a = static_cast<float>(k) * static_cast<float>(M_PI) / 4.0f;
      const Eigen::Vector3f position(5.5f * std::cos(a), 5.5f * std::sin(a), 2.5f);
      const CameraView view = CameraView::fromYawPitch(position, a + static_cast<float>(M_PI), 0.0f,
                                                       120.0f * static_cast<float>(M_PI) / 180.0f,
                                                       90.0f * static_cast<float>(M_PI) / 180.0f, 7.0f);
      auto t0 = Clock::now();
      markView(coverage_mesh, view, coverage_params, &occluder, nullptr, coverage);
      view_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      t0 = Clock::now();
      markView(coverage_mesh, view, coverage_params, &occluder, &external, coverage);
      view_external_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    inspected_total = coverage.inspectedCount();
  }
  std::sort(typical_medians.begin(), typical_medians.end());
  const double typical = typical_medians.empty() ? 0.0 : typical_medians.back();
  std::sort(typical_cpu_medians.begin(), typical_cpu_medians.end());
  const double typical_cpu = typical_cpu_medians.empty() ? 0.0 : typical_cpu_medians.back();
  double load = -1.0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1.0;
    std::fclose(f);
  }

  // A cloud journal record of a semantic at max_points_per_semantic: 300k x (point, view dir).
  std::vector<uint8_t> record(300000 * 6 * sizeof(float));
  for (size_t i = 0; i < record.size(); ++i) record[i] = uint8_t((i * 2654435761u) >> 13);
  std::vector<double> crc_ms, zlib_ms;
  bool crc_same = true;
  for (int r = 0; r < 7; ++r) {
    auto t0 = Clock::now();
    const uint32_t ours = swap::core::crc32(record.data(), record.size());
    crc_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t0 = Clock::now();
    const uint32_t stock = uint32_t(::crc32(::crc32(0L, Z_NULL, 0), record.data(), uInt(record.size())));
    zlib_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    crc_same = crc_same && ours == stock;
  }

  Json out;
  out["benchmark"] = "meshing";
  out["leaf_m"] = ms3(leaf);
  out["repeats"] = repeats;
  out["noise_sigma_m"] = 0.01;
  out["paper_mesh_update_ms"] = 24.0;
  out["typical_semantic_raw_points"] = 10000;
  out["typical_mesh_update_median_ms"] = ms3(typical);
  out["typical_mesh_update_cpu_median_ms"] = ms3(typical_cpu);
  out["meets_paper_budget"] = typical <= 24.0;
  out["load_average_1min"] = ms3(load);
  out["mesh_update"] = std::move(cases);
  Json coverage;
  coverage["mesh_faces"] = coverage_mesh.faces.size();
  coverage["views"] = view_ms.size();
  coverage["inspected_faces_after_ring"] = inspected_total;
  coverage["per_view_median_ms"] = ms3(percentile(view_ms, 0.5));
  coverage["per_view_p90_ms"] = ms3(percentile(view_ms, 0.9));
  coverage["per_view_with_external_occluder_median_ms"] = ms3(percentile(view_external_ms, 0.5));
  coverage["self_occluder_build_median_ms"] = ms3(percentile(occluder_build_ms, 0.5));
  out["coverage"] = std::move(coverage);
  Json checksum;
  checksum["record_bytes"] = record.size();
  checksum["crc32_median_ms"] = ms3(percentile(crc_ms, 0.5));
  checksum["zlib_crc32_median_ms"] = ms3(percentile(zlib_ms, 0.5));
  checksum["same_checksum"] = crc_same;
  out["journal_checksum"] = std::move(checksum);
  swap::bench::printJson(out, 2);
  return 0;
}
