// swap_foxglove: swap's topics and its 3D scene for Foxglove, over the Foxglove WebSocket
// protocol (`swap_foxglove --help`).
#include "dds/service.hpp"
#include "foxglove/foxglove_node.hpp"

int main(int argc, char** argv) {
  return swap::dds::runService<swap::foxglove::FoxgloveNode>(
      "swap_foxglove", argc, argv,
      {"swap_foxglove: every swap topic and the mission's 3D scene for Foxglove (WebSocket, ws://127.0.0.1:8765)",
       {{"--port", "port", "TCP port (0: any free port, logged)"},
        {"--address", "address", "address to listen on (127.0.0.1: this host only)"}}});
}
