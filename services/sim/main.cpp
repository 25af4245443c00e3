// swap_sim: the simulator. Today: offline replay of a path file (see replay.hpp).
#include "sim/replay.hpp"

#include <string>
#include <vector>

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return swap::sim::replayMain(args);
}
