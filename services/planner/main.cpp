// swap_planner: viewpoint planning for SWAP's behaviours over DDS.
#include "dds/service.hpp"
#include "planner/planner_node.hpp"

int main(int argc, char** argv) { return swap::dds::runService<swap::planner::PlannerNode>("swap_planner", argc, argv); }
