// swap_meshing: per-semantic meshing service. Modes: offline (--cloud ...); the DDS mode is added here.
#include "meshing/offline.hpp"

#include <exception>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  namespace m = swap::meshing;
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
      std::cout << m::offlineUsage();
      return args.empty() ? m::kExitUsage : m::kExitOk;
    }
    if (m::isOfflineInvocation(args)) return m::runOffline(m::parseOfflineArgs(args), std::cerr);
    std::cerr << "swap_meshing: no mode selected\n" << m::offlineUsage();
    return m::kExitUsage;
  } catch (const m::UsageError& e) {
    std::cerr << "swap_meshing: " << e.what() << "\n" << m::offlineUsage();
    return m::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "swap_meshing: error: " << e.what() << "\n";
    return 1;
  }
}
