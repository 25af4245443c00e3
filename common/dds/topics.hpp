#pragma once
// Every topic of swap, with the QoS profile (config/dds/swap_profiles.xml) it is used with.
// A writer uses "<qos>_writer", a reader "<qos>_reader". Change QoS in the XML, not here.

#include <string_view>

namespace swap::dds {

struct TopicSpec {
  std::string_view name;  ///< DDS topic name
  std::string_view qos;   ///< QoS class: best_effort_latest, reliable_stream, reliable_queue, reliable_link, reliable_latched, heartbeat
};

namespace topics {
inline constexpr TopicSpec kClock{"swap/sim/clock", "best_effort_latest"};
inline constexpr TopicSpec kVehicleState{"swap/vehicle/state", "best_effort_latest"};
inline constexpr TopicSpec kVehicleCommand{"swap/vehicle/command", "reliable_stream"};
inline constexpr TopicSpec kCloud{"swap/sensor/cloud", "reliable_queue"};
// Topics that cross the robot -> ground station link are reliable but never block their writer
// (reliable_link): a slow or absent ground station must not hold up onboard mapping or planning.
inline constexpr TopicSpec kCamera{"swap/sensor/camera", "reliable_link"};
inline constexpr TopicSpec kMapUpdate{"swap/map/update", "reliable_link"};
/// Only the semantic points of each validated scan (SegmentedCloud), mapping -> meshing: what
/// the ground station needs instead of the full lidar cloud.
inline constexpr TopicSpec kSemanticPoints{"swap/semantic/points", "reliable_link"};
inline constexpr TopicSpec kMapSnapshot{"swap/map/snapshot", "reliable_latched"};
inline constexpr TopicSpec kSemanticMesh{"swap/semantic/mesh", "reliable_latched"};
inline constexpr TopicSpec kPlanRequest{"swap/planner/request", "reliable_stream"};
inline constexpr TopicSpec kPlanResult{"swap/planner/result", "reliable_stream"};
inline constexpr TopicSpec kMissionCommand{"swap/mission/command", "reliable_stream"};
inline constexpr TopicSpec kMissionStatus{"swap/mission/status", "reliable_latched"};
inline constexpr TopicSpec kHealth{"swap/health", "heartbeat"};
inline constexpr TopicSpec kEvalMetrics{"swap/eval/metrics", "reliable_stream"};
}  // namespace topics

}  // namespace swap::dds
