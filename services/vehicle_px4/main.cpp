// swap_vehicle_px4: swap's vehicle on a PX4 autopilot, over PX4's own DDS interface (the Micro
// XRCE-DDS Agent), no ROS. See bridge_node.hpp and README.md.
//   swap_vehicle_px4 [--config F] [--domain N] [--px4-release v1.15|v1.16] [--px4-domain N] [--bounds-world W]
#include "dds/service.hpp"
#include "vehicle_px4/bridge_node.hpp"

int main(int argc, char** argv) {
  return swap::dds::runService<swap::px4::BridgeNode>(
      "swap_vehicle_px4", argc, argv,
      {"swap_vehicle_px4: flies swap's paths through a PX4 autopilot's offboard mode over PX4's DDS interface "
       "(setpoint stream, arming and modes with acks, geofence and speed limits, takeover and failsafe handling); "
       "publishes swap's vehicle state and camera views from PX4's odometry",
       {{"--px4-release", "px4_release", "the flashed PX4 release: v1.15 or v1.16 (message layouts, topic names)"},
        {"--px4-domain", "px4.domain_id", "PX4's DDS domain (UXRCE_DDS_DOM_ID); -1 = swap's"},
        {"--bounds-world", "geofence.bounds_world", "take the geofence's bounds from this world file"},
        {"--on-mission-end", "on_mission_end", "land, return or hold when the mission is done"}}});
}
