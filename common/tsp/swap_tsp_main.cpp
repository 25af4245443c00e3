// swap_tsp FILE.tsp [--time-ms N] [--seed S] [--json] [--tour-out FILE]
// Solves a TSPLIB instance with swap::tsp and prints name, n, tour length and time.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "tsp/solver.hpp"
#include "tsp/tsplib.hpp"

namespace {

void usage(std::ostream& out) {
  out << "usage: swap_tsp FILE.tsp [--time-ms N] [--seed S] [--json] [--tour-out FILE]\n"
         "  --time-ms N     time budget in milliseconds (default 1000; 0 = no limit)\n"
         "  --seed S        random seed (default 1)\n"
         "  --json          print one JSON object instead of text\n"
         "  --tour-out FILE write the tour as a TSPLIB .tour file (1-based)\n";
}

std::string jsonEscape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", ch);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, tour_out;
  bool json = false;
  swap::tsp::SolverParams params;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
        return argv[++i];
      };
      if (arg == "--time-ms") {
        params.time_budget_ms = std::stod(value());
      } else if (arg == "--seed") {
        params.seed = std::stoull(value());
      } else if (arg == "--json") {
        json = true;
      } else if (arg == "--tour-out") {
        tour_out = value();
      } else if (arg == "-h" || arg == "--help") {
        usage(std::cout);
        return 0;
      } else if (!arg.empty() && arg[0] == '-') {
        throw std::invalid_argument("unknown option " + arg);
      } else if (file.empty()) {
        file = arg;
      } else {
        throw std::invalid_argument("more than one instance file given");
      }
    }
    if (file.empty()) throw std::invalid_argument("no instance file given");
  } catch (const std::exception& e) {
    std::cerr << "swap_tsp: " << e.what() << "\n";
    usage(std::cerr);
    return 2;
  }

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
      std::printf(
          "{\"name\": \"%s\", \"n\": %zu, \"length\": %.10g, \"initial_length\": %.10g, \"time_ms\": %.3f, "
          "\"kicks\": %lld, \"stop_reason\": \"%s\", \"seed\": %llu}\n",
          jsonEscape(inst.name).c_str(), inst.dimension, r.length, r.initial_length, r.elapsed_ms,
          static_cast<long long>(r.kicks), swap::tsp::toString(r.stop_reason).c_str(),
          static_cast<unsigned long long>(params.seed));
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
