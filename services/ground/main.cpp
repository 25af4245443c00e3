// swap_ground: the ground station's live web view of the mission, or a replay of a report
// directory (`swap_ground --help`).
#include "dds/service.hpp"
#include "ground/ground_node.hpp"

int main(int argc, char** argv) {
  return swap::dds::runService<swap::ground::GroundNode>(
      "swap_ground", argc, argv,
      {"swap_ground: live web view of the mission (3D map, meshes, paths, coverage, services, commands)",
       {{"--http-port", "http_port", "TCP port of the web page (0: any free port, logged)"},
        {"--bind-address", "bind_address", "address to listen on (127.0.0.1: this host only)"},
        {"--web-root", "web_root", "directory of the page's files (default: the installed page)"},
        {"--replay", "replay", "serve this report directory or MCAP recording (swapctl record) instead of live data"}}});
}
