// swap_tsp FILE.tsp [--time-ms N] [--seed S] [--json] [--tour-out FILE]
// Solves a TSPLIB instance with swap::tsp and prints name, n, tour length and time.

#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/cli.hpp"
#include "tsp/solver.hpp"
#include "tsp/tsplib.hpp"

int main(int argc, char** argv) {
  std::string file, tour_out;
  bool json = false;
  swap::tsp::SolverParams params;
  CLI::App app{"Solves a TSPLIB instance with swap's TSP solver and prints name, n, tour length and time."};
  app.option_defaults()->always_capture_default();
  app.add_option("FILE.tsp", file, "TSPLIB instance")->required()->check(CLI::ExistingFile);
  app.add_option("--time-ms", params.time_budget_ms, "time budget in milliseconds; <= 0: no limit")->type_name("N");
  app.add_option("--seed", params.seed, "random seed")->type_name("S");
  app.add_flag("--json", json, "print one JSON object instead of text");
  app.add_option("--tour-out", tour_out, "write the tour as a TSPLIB .tour file (1-based)")->type_name("FILE");
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;

  try {
    const swap::tsp::TsplibInstance inst = swap::tsp::readTsplib(file);
    const swap::tsp::Result r = swap::tsp::solveTour(inst.distances, params);
    if (!tour_out.empty()) {
      std::ofstream out(tour_out);
      out << "NAME : " << inst.name << ".tour\nTYPE : TOUR\nDIMENSION : " << inst.dimension << "\nTOUR_SECTION\n";
      for (std::size_t v : r.order) out << v + 1 << "\n";
      out << "-1\nEOF\n";
      if (!out) throw std::runtime_error("cannot write " + tour_out);
    }
    if (json) {
      nlohmann::ordered_json j;
      j["name"] = inst.name;
      j["n"] = inst.dimension;
      j["length"] = r.length;
      j["initial_length"] = r.initial_length;
      j["time_ms"] = std::round(r.elapsed_ms * 1e3) / 1e3;  // 3 decimals, as before
      j["kicks"] = static_cast<long long>(r.kicks);
      j["stop_reason"] = swap::tsp::toString(r.stop_reason);
      j["seed"] = static_cast<unsigned long long>(params.seed);
      std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
    } else {
      std::printf(
          "name      %s\nn         %zu\nlength    %.10g\ninitial   %.10g\ntime_ms   %.3f\nkicks     %lld\nstop      "
          "%s\n",
          inst.name.c_str(), inst.dimension, r.length, r.initial_length, r.elapsed_ms, static_cast<long long>(r.kicks),
          swap::tsp::toString(r.stop_reason).c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "swap_tsp: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
