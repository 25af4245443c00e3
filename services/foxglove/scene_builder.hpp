#pragma once
// The 3D scene as it changes: fed swap's messages, it says what to send on each scene channel
// (scene.hpp's conversions, serialized). One builder serves the live server (swap_foxglove) and
// the recorder (swapctl record), so a recording shows what Foxglove showed live.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "map/map_replica.hpp"
#include "swap_msgs/map.h"
#include "swap_msgs/mission.h"
#include "swap_msgs/semantic.h"
#include "swap_msgs/sensor.h"
#include "swap_msgs/vehicle.h"

namespace swap::foxglove {

struct SceneParams {
  double mesh_resend_s = 5.0;   ///< every mesh again after this long (clients that joined late)
  double map_period_s = 2.0;    ///< the occupied map's cloud at most this often
  std::size_t max_map_points = 200000;
  bool map_unchanged_too = true;  ///< the map every period even if unchanged (live: for clients that join)
};

/// A scene channel: its topic and the Foxglove schema of its messages.
struct SceneChannel {
  const char* topic;
  const char* schema_name;
};
inline constexpr SceneChannel kSceneChannels[] = {{"/scene/meshes", "foxglove::SceneUpdate"},
                                                  {"/scene/paths", "foxglove::SceneUpdate"},
                                                  {"/scene/camera", "foxglove::SceneUpdate"},
                                                  {"/scene/map", "foxglove::PointCloud"},
                                                  {"/tf", "foxglove::FrameTransform"}};

/// Thread-safe: the on* calls come from DDS threads, step from one other thread.
class SceneBuilder {
 public:
  explicit SceneBuilder(SceneParams params = {}) : params_(params) {}

  void onMesh(const msgs::semantic::SemanticMesh& mesh);
  void onVehicle(const msgs::vehicle::VehicleState& state);
  void onCamera(const msgs::sensor::CameraView& view);
  void onStatus(const msgs::mission::MissionStatus& status);
  void onPathCommand(const msgs::vehicle::PathCommand& command);
  void onSnapshot(const msgs::mapping::MapSnapshot& snapshot);
  void onUpdate(const msgs::mapping::MapUpdate& update);

  struct Message {
    std::size_t channel;  ///< index into kSceneChannels
    std::vector<uint8_t> bytes;
  };
  /// The scene's messages at `now_ns`: frames and frustum every time, paths and meshes when they
  /// changed (meshes also every mesh_resend_s), the map every map_period_s when it changed.
  /// `wanted[i]` false skips channel i (nobody listens).
  std::vector<Message> step(uint64_t now_ns, const std::vector<bool>& wanted);

 private:
  SceneParams params_;
  std::mutex mutex_;
  std::map<uint16_t, msgs::semantic::SemanticMesh> meshes_;
  std::map<uint16_t, uint64_t> sent_revision_;
  std::optional<msgs::vehicle::VehicleState> vehicle_;
  std::optional<msgs::sensor::CameraView> camera_;
  std::optional<msgs::mission::MissionStatus> status_;
  std::vector<msgs::vehicle::Waypoint> planned_;
  bool paths_changed_ = false;
  map::MapReplica map_;
  uint64_t map_seq_sent_ = UINT64_MAX;
  std::chrono::steady_clock::time_point last_mesh_resend_{}, last_map_{};
};

}  // namespace swap::foxglove
