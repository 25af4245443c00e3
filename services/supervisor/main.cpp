// swap_supervisor: the SWAP mission (behaviour switching, budgets, commands, failsafes) over DDS
// (`swap_supervisor --help`).
#include "dds/service.hpp"
#include "supervisor/supervisor_node.hpp"

int main(int argc, char** argv) {
  return swap::dds::runService<swap::supervisor::SupervisorNode>(
      "swap_supervisor", argc, argv,
      {"swap_supervisor: the mission - behaviour switching, time budgets, ground commands, failsafes",
       {{"--auto-start", "auto_start", "start the mission without a ground command", true},
        {"--exit-when-done", "exit_when_done", "end the process when the mission ends", true},
        {"--duration", "mission_time_budget_s", "[s] mission time budget"},
        {"--exploration-only", "exploration_only", "explore for the whole mission (the baselines)", true},
        {"--state-dir", "state_dir", "the mission is saved here and resumed at start"},
        {"--vehicle-service", "services.vehicle", "the vehicle's heartbeat name (swap_sim, swap_vehicle_px4)"}}});
}
