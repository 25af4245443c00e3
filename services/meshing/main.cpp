// swap_meshing: per-semantic meshing. Two modes:
//   swap_meshing --cloud IN.ply|IN.pcd [--label L] --out MESH.ply   offline, for post-flight work
//   swap_meshing [--config F] [--domain N] [--clock sim] [--state-dir D]   the DDS service
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "dds/service.hpp"
#include "meshing/meshing_node.hpp"
#include "meshing/offline.hpp"

int main(int argc, char** argv) {
  namespace m = swap::meshing;
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::cout << m::offlineUsage()
              << "\nService mode: swap_meshing [--config F] [--domain N] [--clock wall|sim] [--state-dir D]\n";
    return m::kExitOk;
  }
  if (!m::isOfflineInvocation(args)) return swap::dds::runService<m::MeshingNode>("swap_meshing", argc, argv);
  try {
    return m::runOffline(m::parseOfflineArgs(args), std::cerr);
  } catch (const m::UsageError& e) {
    std::cerr << "swap_meshing: " << e.what() << "\n(run 'swap_meshing --help' for usage)\n";
    return m::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "swap_meshing: error: " << e.what() << "\n";
    return 1;
  }
}
