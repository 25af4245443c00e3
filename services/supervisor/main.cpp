// swap_supervisor: the SWAP mission (behaviour switching, budgets, commands, failsafes) over DDS.
#include "dds/service.hpp"
#include "supervisor/supervisor_node.hpp"

int main(int argc, char** argv) {
  return swap::dds::runService<swap::supervisor::SupervisorNode>("swap_supervisor", argc, argv);
}
