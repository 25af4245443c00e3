// swap_bench_tsp [--data DIR] [--seeds N] [--time-ms N] [--json]
// Solves every TSPLIB instance in DIR with several seeds at the default solver settings and
// prints one JSON object: per-instance median time and gap to the optimum in optimal.tsv.
// DIR defaults to $SWAP_SHARED_DIR/data/tsplib, then /work/shared/data/tsplib, then
// ../shared/data/tsplib (the CI layout, relative to the repository root).

#include "bench/bench_support.hpp"
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tsp/solver.hpp"
#include "tsp/tsplib.hpp"

namespace fs = std::filesystem;

namespace {

using swap::bench::median;

std::string findDataDir(const std::string& given) {
  if (!given.empty()) return given;
  std::vector<std::string> candidates;
  if (const char* shared = std::getenv("SWAP_SHARED_DIR")) candidates.push_back(std::string(shared) + "/data/tsplib");
  candidates.push_back("/work/shared/data/tsplib");
  candidates.push_back("../shared/data/tsplib");
  for (const auto& c : candidates) {
    if (fs::is_directory(c)) return c;
  }
  return "";
}

/// optimal.tsv: header line, then name, dimension, edge_weight_type, optimal_length.
std::map<std::string, double> readOptima(const fs::path& file) {
  std::map<std::string, double> out;
  std::ifstream in(file);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }
    std::istringstream row(line);
    std::string name, dim, type;
    double opt = 0.0;
    if (row >> name >> dim >> type >> opt) out[name] = opt;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data_arg;
  int seeds = 5;
  swap::tsp::SolverParams params;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--json") continue;  // JSON is the only output format
    if ((arg == "--data" || arg == "--seeds" || arg == "--time-ms") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (arg == "--data") data_arg = v;
      if (arg == "--seeds") seeds = std::max(1, std::atoi(v.c_str()));
      if (arg == "--time-ms") params.time_budget_ms = std::atof(v.c_str());
      continue;
    }
    std::cerr << "usage: swap_bench_tsp [--data DIR] [--seeds N] [--time-ms N] [--json]\n";
    return 2;
  }
  const std::string dir = findDataDir(data_arg);
  if (dir.empty() || !fs::is_directory(dir)) {
    std::cerr << "swap_bench_tsp: TSPLIB directory not found (use --data DIR or SWAP_SHARED_DIR)\n";
    return 1;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".tsp") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  const auto optima = readOptima(fs::path(dir) / "optimal.tsv");

  std::ostringstream rows;
  std::vector<double> all_gaps;
  double max_ms = 0.0;
  bool valid = true;
  for (std::size_t f = 0; f < files.size(); ++f) {
    swap::tsp::TsplibInstance inst;
    try {
      inst = swap::tsp::readTsplib(files[f].string());
    } catch (const std::exception& e) {
      std::cerr << "skipping: " << e.what() << "\n";
      continue;
    }
    const std::string name = inst.name.empty() ? files[f].stem().string() : inst.name;
    const auto opt_it = optima.find(name);
    std::vector<double> lengths, times, gaps;
    for (int s = 1; s <= seeds; ++s) {
      params.seed = static_cast<std::uint64_t>(s);
      const auto r = swap::tsp::solveTour(inst.distances, params);
      if (!swap::tsp::isPermutation(r.order, inst.dimension)) valid = false;
      lengths.push_back(r.length);
      times.push_back(r.elapsed_ms);
      max_ms = std::max(max_ms, r.elapsed_ms);
      if (opt_it != optima.end()) {
        gaps.push_back(100.0 * (r.length - opt_it->second) / opt_it->second);
        all_gaps.push_back(gaps.back());
      }
    }
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s    {\"name\": \"%s\", \"n\": %zu, \"optimal\": %s, \"median_length\": %.10g, "
                  "\"best_length\": %.10g, \"median_gap_pct\": %s, \"max_gap_pct\": %s, \"median_ms\": %.3f, "
                  "\"max_ms\": %.3f}",
                  rows.tellp() > 0 ? ",\n" : "", name.c_str(), inst.dimension,
                  opt_it != optima.end() ? std::to_string(opt_it->second).c_str() : "null", median(lengths),
                  *std::min_element(lengths.begin(), lengths.end()),
                  gaps.empty() ? "null" : std::to_string(median(gaps)).c_str(),
                  gaps.empty() ? "null" : std::to_string(*std::max_element(gaps.begin(), gaps.end())).c_str(),
                  median(times), *std::max_element(times.begin(), times.end()));
    rows << buf;
    std::cerr << name << ": n=" << inst.dimension << " median length " << median(lengths) << ", median "
              << median(times) << " ms\n";
  }
  double mean_gap = 0.0;
  for (double g : all_gaps) mean_gap += g;
  if (!all_gaps.empty()) mean_gap /= static_cast<double>(all_gaps.size());
  std::printf(
      "{\n  \"benchmark\": \"tsp\",\n  \"data_dir\": \"%s\",\n  \"seeds\": %d,\n  \"time_budget_ms\": %.1f,\n"
      "  \"instances\": [\n%s\n  ],\n  \"mean_gap_pct\": %.4f,\n  \"max_ms\": %.3f,\n  \"valid_tours\": %s\n}\n",
      dir.c_str(), seeds, params.time_budget_ms, rows.str().c_str(), mean_gap, max_ms, valid ? "true" : "false");
  return valid ? 0 : 1;
}
