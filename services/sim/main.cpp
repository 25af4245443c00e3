// swap_sim: the simulator. Two modes:
//   swap_sim --world W --path P.csv --out DIR   offline replay of a path (see replay.hpp)
//   swap_sim --world W --describe               the world's semantics and reachability as JSON
//   swap_sim [--config F] [--domain N] [--world W] [--duration S] [--out DIR] [--seed N]
//            [--real-time-factor F]             the simulated robot over DDS
#include <algorithm>
#include <string>
#include <vector>

#include "dds/service.hpp"
#include "sim/replay.hpp"
#include "sim/sim_node.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const bool offline = std::any_of(args.begin(), args.end(), [](const std::string& a) {
    return a == "--path" || a == "--describe" || a == "--help" || a == "-h";
  });
  if (offline) return swap::sim::replayMain(args);
  return swap::dds::runService<swap::sim::SimNode>("swap_sim", argc, argv);
}
