// swap_planner: viewpoint planning for SWAP's behaviours over DDS (`swap_planner --help`).
#include "dds/service.hpp"
#include "planner/planner_node.hpp"

int main(int argc, char** argv) {
  return swap::dds::runService<swap::planner::PlannerNode>(
      "swap_planner", argc, argv,
      {"swap_planner: exploration, hole coverage, inspection and return-home paths on request",
       {{"--mode", "mode", "swap, or a baseline: gbplanner | gbplanner_mod"},
        {"--sensor", "sensor",
         "the range sensor: a preset of <data dir>/sensors/ (os0-128, vlp-16, d455, ...) or a file"}}});
}
