// swap_meshing: per-semantic meshing. Two modes:
//   swap_meshing --cloud IN.ply|IN.pcd|IN.xyz [--label L] --out MESH.ply   offline, for post-flight work
//   swap_meshing [--config F] [--domain N] [--clock sim] [--state-dir D]   the DDS service
#include <algorithm>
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
  if (!m::isOfflineInvocation(args))
    return swap::dds::runService<m::MeshingNode>(
        "swap_meshing", argc, argv,
        {"swap_meshing: per-semantic meshes (Advancing Front), their holes and camera inspection state "
         "(offline mode: swap_meshing --cloud IN --out MESH.ply; its options: swap_meshing --cloud x --help)",
         {{"--state-dir", "state_dir", "clouds journaled and camera marks saved here, restored at start"},
          {"--sensor", "sensor",
           "the range sensor: a preset of <data dir>/sensors/ (os0-128, vlp-16, d455, ...) or a file"}}});
  if (std::find(args.begin(), args.end(), "--help") != args.end() ||
      std::find(args.begin(), args.end(), "-h") != args.end()) {
    std::cout << m::offlineUsage();
    return m::kExitOk;
  }
  try {
    return m::runOffline(m::parseOfflineArgs(args), std::cerr);
  } catch (const m::UsageError& e) {
    std::cerr << "swap_meshing: " << e.what() << "\n(run 'swap_meshing --cloud x --help' for usage)\n";
    return m::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "swap_meshing: error: " << e.what() << "\n";
    return 1;
  }
}
