#pragma once
// The DDS node of swap_foxglove: every swap topic is a Foxglove channel (its IDL as an `omgidl`
// schema, the samples' CDR bytes as they came off the wire), and swap's mission is a 3D scene on
// the channels /scene/meshes, /scene/paths, /scene/camera, /scene/map (foxglove::SceneUpdate,
// PointCloud) and /tf (foxglove::FrameTransform), built from the same topics. A ground tool: it
// reads, never writes, DDS.

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "core/config.hpp"
#include "dds/endpoints.hpp"
#include "dds/raw.hpp"
#include "dds/service.hpp"
#include "foxglove/ws_server.hpp"
#include "map/map_replica.hpp"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap::foxglove {

struct FoxgloveNodeParams {
  ServerOptions server;
  double scene_rate_hz = 5.0;       ///< frames, camera and paths
  double mesh_resend_s = 5.0;       ///< every mesh again after this long (clients that joined late)
  double map_period_s = 2.0;        ///< the occupied map's cloud at most this often
  std::size_t max_map_points = 200000;

  static FoxgloveNodeParams fromConfig(const core::Config& config);
};

class FoxgloveNode : public dds::Node {
 public:
  FoxgloveNode(dds::Service& service, const core::Config& config);
  ~FoxgloveNode() override;
  /// Publishes the scene that changed (on the main thread, at scene_rate_hz).
  void step() override;
  std::chrono::milliseconds period() const override;

 private:
  void forwardTopics();
  void subscribeScene();
  void publishMeshes(uint64_t now_ns);
  void publishMap(uint64_t now_ns);

  dds::Service& service_;
  FoxgloveNodeParams params_;
  std::unique_ptr<Server> server_;  // before the readers: they publish through it
  // The wire's bytes come through a participant of their own: the scene's typed readers of the
  // same topics are in the service's (dds::Participant::rawTopic).
  std::unique_ptr<dds::Participant> wire_;
  std::vector<std::unique_ptr<dds::RawReader>> raw_readers_;
  struct SceneChannels {
    uint32_t meshes = 0, paths = 0, camera = 0, map = 0, tf = 0;
  } scene_;

  std::mutex mutex_;  // the scene's inputs below
  std::map<uint16_t, msgs::semantic::SemanticMesh> meshes_;
  std::map<uint16_t, uint64_t> sent_revision_;
  std::optional<msgs::vehicle::VehicleState> vehicle_;
  std::optional<msgs::sensor::CameraView> camera_;
  std::optional<msgs::mission::MissionStatus> status_;
  std::vector<msgs::vehicle::Waypoint> planned_;
  bool paths_changed_ = false;
  map::MapReplica map_;

  std::unique_ptr<dds::Reader<msgs::semantic::SemanticMeshPubSubType>> mesh_reader_;
  std::unique_ptr<dds::Reader<msgs::vehicle::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msgs::sensor::CameraViewPubSubType>> camera_reader_;
  std::unique_ptr<dds::Reader<msgs::mission::MissionStatusPubSubType>> status_reader_;
  std::unique_ptr<dds::Reader<msgs::vehicle::PathCommandPubSubType>> command_reader_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapSnapshotPubSubType>> snapshot_reader_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapUpdatePubSubType>> update_reader_;
  std::chrono::steady_clock::time_point last_mesh_resend_{}, last_map_{};
  uint64_t map_seq_sent_ = 0;
};

}  // namespace swap::foxglove
