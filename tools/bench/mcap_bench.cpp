// MCAP recording benchmark: lidar scans of a world, laid out as swap_sim publishes them (float
// xyz, label and flags per point), written through swap's MCAP writer with each compression,
// against plain fwrite of the same bytes (what the recorder's previous format did per sample).
// Prints one JSON object: per variant the median write throughput (MB/s of samples), the file's
// size relative to the samples, and the median time to read the file back.
//
//   swap_bench_mcap [--world PATH] [--scans N] [--repeats N] [--json]
#include "bench/bench_support.hpp"
#include "core/temp_dir.hpp"
#include "mcap/mcap.hpp"
#include "sim/lidar.hpp"
#include "sim/world.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace {

using swap::bench::median;

/// One scan's sample bytes: an encapsulation header, then x, y, z (float), label (u16) and a
/// no-return flag (u8) per point, as the CDR of a SegmentedCloud lays them out in the main.
std::vector<uint8_t> sampleBytes(const swap::sim::SegmentedScan& s) {
  std::vector<uint8_t> b = {0, 1, 0, 0};
  b.reserve(4 + s.size() * 15);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const float xyz[3] = {s.points[k].x(), s.points[k].y(), s.points[k].z()};
    const auto label = static_cast<uint16_t>(s.semantic_ids[k]);
    const uint8_t flag = s.no_return[k] ? 1 : 0;
    const auto* p = reinterpret_cast<const uint8_t*>(xyz);
    b.insert(b.end(), p, p + sizeof xyz);
    b.insert(b.end(), reinterpret_cast<const uint8_t*>(&label), reinterpret_cast<const uint8_t*>(&label) + 2);
    b.push_back(flag);
  }
  return b;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace swap::sim;
  std::string world_path = swap::bench::defaultWorldFile();
  int scans = 40, repeats = 5;
  CLI::App app{"MCAP benchmark: lidar samples through swap's MCAP writer (none, lz4, zstd) against plain fwrite."};
  swap::bench::addCommonOptions(app);
  swap::bench::addWorldOption(app, world_path);
  app.add_option("--scans", scans, "lidar scans written per run")->check(swap::bench::atLeast(1));
  app.add_option("--repeats", repeats, "runs per variant (medians)")->check(swap::bench::atLeast(1));
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  try {
    const World world = loadWorld(world_path);
    const RayCaster caster(world.soup);
    const Lidar lidar(caster, LidarParams{});
    std::vector<std::vector<uint8_t>> samples;
    uint64_t total = 0;
    const auto poses = swap::bench::flightPoses(world, caster, static_cast<std::size_t>(scans));
    for (std::size_t i = 0; i < poses.size(); ++i) {
      samples.push_back(sampleBytes(lidar.scan(poses[i], i, 0.0, 1)));
      total += samples.back().size();
    }
    std::cerr << "swap_bench_mcap: " << samples.size() << " scans, " << double(total) / 1e6 << " MB\n";
    swap::core::TempDir dir("swap-bench-mcap");
    const std::string path = dir.file("bench.mcap");
    swap::bench::Json out = {{"world", std::filesystem::path(world_path).filename().string()},
                             {"scans", samples.size()},
                             {"sample_mb", swap::bench::rounded(double(total) / 1e6, 2)}};
    // The reference: each sample appended with fwrite, no framing, index or compression.
    std::vector<double> raw_s;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      std::FILE* f = std::fopen(path.c_str(), "wb");
      if (!f) throw std::runtime_error(path + ": cannot write");
      for (const auto& s : samples) std::fwrite(s.data(), 1, s.size(), f);
      std::fclose(f);
      raw_s.push_back(secondsSince(t0));
    }
    out["fwrite"] = {{"write_mb_per_s", swap::bench::rounded(double(total) / 1e6 / median(raw_s), 0)}};
    for (const auto how : {swap::mcap::Compression::kNone, swap::mcap::Compression::kLz4, swap::mcap::Compression::kZstd}) {
      std::vector<double> write_s, read_s;
      double size_ratio = 0;
      for (int r = 0; r < repeats; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        {
          swap::mcap::WriterOptions o;
          o.compression = how;
          swap::mcap::Writer w(path, o);
          const auto ch = w.addChannel("swap/sensor/cloud", 0, "cdr", {});
          uint64_t t = 0;
          for (const auto& s : samples) {
            t += 100'000'000;  // 10 Hz
            w.write(ch, t, t, s.data(), s.size());
          }
          w.close();
        }
        write_s.push_back(secondsSince(t0));
        size_ratio = double(std::filesystem::file_size(path)) / double(total);
        t0 = std::chrono::steady_clock::now();
        swap::mcap::Reader reader(path);
        swap::mcap::Message m;
        std::size_t n = 0;
        while (reader.next(m)) ++n;
        if (n != samples.size()) throw std::runtime_error("read back " + std::to_string(n) + " messages");
        read_s.push_back(secondsSince(t0));
      }
      const std::string name = how == swap::mcap::Compression::kNone ? "none" : swap::mcap::compressionName(how);
      out["mcap_" + name] = {{"write_mb_per_s", swap::bench::rounded(double(total) / 1e6 / median(write_s), 0)},
                             {"read_mb_per_s", swap::bench::rounded(double(total) / 1e6 / median(read_s), 0)},
                             {"file_per_sample_bytes", swap::bench::rounded(size_ratio, 3)}};
    }
    swap::bench::printJson(out, 1);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "swap_bench_mcap: " << e.what() << "\n";
    return 1;
  }
}
