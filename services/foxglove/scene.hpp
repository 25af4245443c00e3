#pragma once
// swap's mission as Foxglove's 3D scene (foxglove:: schemas, idl/foxglove): the meshes coloured by
// inspection state, the occupied map, the flown and planned paths, the robot's and the camera's
// frames and the camera's frustum. Pure conversions, no DDS: the node feeds them and sends the
// result. Every timestamp is the caller's `stamp_ns` (one clock for the whole scene: Foxglove
// looks transforms up by time). Frames: `world` (swap's, z up), `base_link` (the robot's body),
// `camera` (the optical frame: x forward, y left, z up).

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <vector>

#include "foxglove_msgs/foxglove.h"
#include "swap_msgs/mission.h"
#include "swap_msgs/semantic.h"
#include "swap_msgs/sensor.h"
#include "swap_msgs/vehicle.h"

namespace octomap {
class OcTree;
}

namespace swap::foxglove {

inline constexpr const char* kWorldFrame = "world";
inline constexpr const char* kBodyFrame = "base_link";
inline constexpr const char* kCameraFrame = "camera";

::foxglove::Time timeOf(uint64_t stamp_ns);

/// Entity `semantic/<id>`: the faces as a triangle list, green where inspected, grey where not.
::foxglove::SceneEntity meshEntity(const msgs::semantic::SemanticMesh& mesh, uint64_t stamp_ns);
/// Entities `path/flown` (the decimated trajectory so far) and `path/planned` (the path the
/// vehicle was last commanded; none while it holds).
::foxglove::SceneUpdate pathsUpdate(const msgs::mission::MissionStatus& status,
                                    const std::vector<msgs::vehicle::Waypoint>& planned, uint64_t stamp_ns);
/// world -> base_link from the vehicle's state.
::foxglove::FrameTransform bodyFrame(const msgs::vehicle::VehicleState& state, uint64_t stamp_ns);
/// world -> camera from a camera view.
::foxglove::FrameTransform cameraFrame(const msgs::sensor::CameraView& view, uint64_t stamp_ns);
/// Entity `camera/frustum` in the camera frame: the field of view out to its range (lines).
::foxglove::SceneEntity frustumEntity(const msgs::sensor::CameraView& view, uint64_t stamp_ns);
/// The occupied voxels' centres (float32 x, y, z in `world`), at most `max_points`; a pruned
/// leaf is its finest voxels while they fit.
::foxglove::PointCloud occupiedCloud(const octomap::OcTree& tree, std::size_t max_points, uint64_t stamp_ns);

/// The bytes Foxglove decodes with the `cdr` encoding: Fast DDS's serialization (encapsulation
/// header, then XCDR1), as any swap sample on the wire.
template <class PubSubType>
std::vector<uint8_t> cdrBytes(const typename PubSubType::type& message) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&message);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) return {};
  return {payload.data, payload.data + payload.length};
}

}  // namespace swap::foxglove
