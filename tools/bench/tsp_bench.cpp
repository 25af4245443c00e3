// swap_bench_tsp [--data DIR] [--seeds N] [--time-ms N] [--json]
// Solves every TSPLIB instance in DIR with several seeds at the default solver settings and
// prints one JSON object: per-instance median time and gap to the optimum in optimal.tsv.
// DIR defaults to $SWAP_SHARED_DIR/data/tsplib, then /work/shared/data/tsplib, then
// ../shared/data/tsplib (the CI layout, relative to the repository root).

#include "bench/bench_support.hpp"
#include <algorithm>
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
  CLI::App app{"TSP benchmark: every TSPLIB instance of a directory with several seeds, time and gap to the optimum."};
  swap::bench::addCommonOptions(app);
  app.add_option("--data", data_arg,
                 "TSPLIB directory (default: $SWAP_SHARED_DIR/data/tsplib, /work/shared/data/tsplib, "
                 "../shared/data/tsplib)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--seeds", seeds, "seeds 1..N per instance")->check(swap::bench::atLeast(1));
  app.add_option("--time-ms", params.time_budget_ms, "solver time budget [ms]; <= 0: no limit");
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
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

  using swap::bench::Json;
  using swap::bench::rounded;
  using swap::bench::significant;
  Json rows = Json::array();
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
    // Numbers as printed before: lengths %.10g, optimum and gaps std::to_string (6 decimals), times %.3f.
    Json row;
    row["name"] = name;
    row["n"] = inst.dimension;
    row["optimal"] = opt_it != optima.end() ? rounded(opt_it->second, 6) : Json(nullptr);
    row["median_length"] = significant(median(lengths), 10);
    row["best_length"] = significant(*std::min_element(lengths.begin(), lengths.end()), 10);
    row["median_gap_pct"] = gaps.empty() ? Json(nullptr) : rounded(median(gaps), 6);
    row["max_gap_pct"] = gaps.empty() ? Json(nullptr) : rounded(*std::max_element(gaps.begin(), gaps.end()), 6);
    row["median_ms"] = rounded(median(times), 3);
    row["max_ms"] = rounded(*std::max_element(times.begin(), times.end()), 3);
    rows.push_back(std::move(row));
    std::cerr << name << ": n=" << inst.dimension << " median length " << median(lengths) << ", median "
              << median(times) << " ms\n";
  }
  double mean_gap = 0.0;
  for (double g : all_gaps) mean_gap += g;
  if (!all_gaps.empty()) mean_gap /= static_cast<double>(all_gaps.size());
  Json out;
  out["benchmark"] = "tsp";
  out["data_dir"] = dir;
  out["seeds"] = seeds;
  out["time_budget_ms"] = rounded(params.time_budget_ms, 1);
  out["instances"] = std::move(rows);
  out["mean_gap_pct"] = rounded(mean_gap, 4);
  out["max_ms"] = rounded(max_ms, 3);
  out["valid_tours"] = valid;
  swap::bench::printJson(out, 2);
  return valid ? 0 : 1;
}
