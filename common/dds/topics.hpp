#pragma once
// Every topic of swap: its name, its message type and the QoS profile it is used with
// (config/dds/swap_profiles.xml). A writer uses "<qos>_writer", a reader "<qos>_reader". The
// message type is part of the topic, so a Writer or Reader of the wrong type does not compile.
// Change QoS in the XML, not here.

#include <string_view>

namespace swap::msgs {
namespace sim { class ClockPubSubType; }
namespace vehicle { class VehicleStatePubSubType; class PathCommandPubSubType; }
namespace sensor { class SegmentedCloudPubSubType; class CameraViewPubSubType; }
namespace mapping { class MapUpdatePubSubType; class MapSnapshotPubSubType; }
namespace semantic { class SemanticMeshPubSubType; }
namespace planner { class PlanRequestPubSubType; class PlanResultPubSubType; }
namespace mission { class MissionCommandPubSubType; class MissionStatusPubSubType; }
namespace health { class HeartbeatPubSubType; }
namespace eval { class EvalMetricsPubSubType; }
}  // namespace swap::msgs

namespace swap::dds {

/// A topic whose samples are of the IDL type behind `PubSubT` (the fastddsgen type support).
template <class PubSubT>
struct Topic {
  using PubSubType = PubSubT;
  std::string_view name;  ///< DDS topic name
  std::string_view qos;   ///< QoS class: best_effort_latest, reliable_stream, reliable_queue, reliable_link, reliable_latched, heartbeat, px4_in, px4_out
  std::string_view type_name = {};  ///< the type's name on the wire; empty: the IDL's (PX4's differ, px4/px4_interface.hpp)
};

namespace topics {
inline constexpr Topic<msgs::sim::ClockPubSubType> kClock{"swap/sim/clock", "best_effort_latest"};
inline constexpr Topic<msgs::vehicle::VehicleStatePubSubType> kVehicleState{"swap/vehicle/state", "best_effort_latest"};
inline constexpr Topic<msgs::vehicle::PathCommandPubSubType> kVehicleCommand{"swap/vehicle/command", "reliable_stream"};
inline constexpr Topic<msgs::sensor::SegmentedCloudPubSubType> kCloud{"swap/sensor/cloud", "reliable_queue"};
// Topics that cross the robot -> ground station link are reliable but never block their writer
// (reliable_link): a slow or absent ground station must not hold up onboard mapping or planning.
inline constexpr Topic<msgs::sensor::CameraViewPubSubType> kCamera{"swap/sensor/camera", "reliable_link"};
inline constexpr Topic<msgs::mapping::MapUpdatePubSubType> kMapUpdate{"swap/map/update", "reliable_link"};
/// Only the semantic points of each validated scan, mapping -> meshing: what the ground station
/// needs instead of the full lidar cloud.
inline constexpr Topic<msgs::sensor::SegmentedCloudPubSubType> kSemanticPoints{"swap/semantic/points", "reliable_link"};
inline constexpr Topic<msgs::mapping::MapSnapshotPubSubType> kMapSnapshot{"swap/map/snapshot", "reliable_latched"};
inline constexpr Topic<msgs::semantic::SemanticMeshPubSubType> kSemanticMesh{"swap/semantic/mesh", "reliable_latched"};
inline constexpr Topic<msgs::planner::PlanRequestPubSubType> kPlanRequest{"swap/planner/request", "reliable_stream"};
inline constexpr Topic<msgs::planner::PlanResultPubSubType> kPlanResult{"swap/planner/result", "reliable_stream"};
inline constexpr Topic<msgs::mission::MissionCommandPubSubType> kMissionCommand{"swap/mission/command", "reliable_stream"};
inline constexpr Topic<msgs::mission::MissionStatusPubSubType> kMissionStatus{"swap/mission/status", "reliable_latched"};
inline constexpr Topic<msgs::health::HeartbeatPubSubType> kHealth{"swap/health", "heartbeat"};
inline constexpr Topic<msgs::eval::EvalMetricsPubSubType> kEvalMetrics{"swap/eval/metrics", "reliable_stream"};

/// Calls f(topic) for every topic above, in this order.
template <class F>
void forEach(F&& f) {
  f(kClock), f(kVehicleState), f(kVehicleCommand), f(kCloud), f(kCamera), f(kMapUpdate), f(kSemanticPoints);
  f(kMapSnapshot), f(kSemanticMesh), f(kPlanRequest), f(kPlanResult), f(kMissionCommand), f(kMissionStatus);
  f(kHealth), f(kEvalMetrics);
}
}  // namespace topics

}  // namespace swap::dds
