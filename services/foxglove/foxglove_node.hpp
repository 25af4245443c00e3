#pragma once
// The DDS node of swap_foxglove: every swap topic is a Foxglove channel (its IDL as an `omgidl`
// schema, the samples' CDR bytes as they came off the wire), and swap's mission is a 3D scene on
// the channels /scene/meshes, /scene/paths, /scene/camera, /scene/map (foxglove::SceneUpdate,
// PointCloud) and /tf (foxglove::FrameTransform), built from the same topics. A ground tool: it
// only reads DDS, unless `commands` is on: then a client may publish a mission command on
// /swap/command (JSON {"command": "pause", "confirm": "pause"}), sent as swapctl sends it, with
// this process's DDS identity (under DDS-Security only an operator's may).

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "core/config.hpp"
#include "dds/endpoints.hpp"
#include "dds/raw.hpp"
#include "dds/service.hpp"
#include "foxglove/scene_builder.hpp"
#include "foxglove/ws_server.hpp"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap::foxglove {

struct FoxgloveNodeParams {
  ServerOptions server;
  double scene_rate_hz = 5.0;       ///< frames, camera and paths
  SceneParams scene;
  bool commands = false;            ///< accept mission commands from Foxglove clients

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
  ClientAnswer onClientMessage(const ClientMessage& message);
  /// Writes the command in flight again each second until the supervisor's status answers it
  /// (its id in last_command) or 10 s pass: a write before the supervisor's reader matched, or
  /// lost to a pair left silent, is repeated; the supervisor acts on each id once.
  void resendPending();

  dds::Service& service_;
  FoxgloveNodeParams params_;
  std::unique_ptr<dds::Writer<msgs::mission::MissionCommandPubSubType>> commands_;  // with `commands` only
  std::string commands_unavailable_;  // why commands cannot be sent ("" = they can)
  struct Pending {
    msgs::mission::MissionCommand command;
    std::chrono::steady_clock::time_point next, deadline;
  };
  std::mutex pending_mutex_;
  std::optional<Pending> pending_;  // the last command sent, until answered
  std::unique_ptr<Server> server_;  // before the readers: they publish through it
  // The wire's bytes come through a participant of their own: the scene's typed readers of the
  // same topics are in the service's (dds::Participant::rawTopic).
  std::unique_ptr<dds::Participant> wire_;
  std::vector<std::unique_ptr<dds::RawReader>> raw_readers_;

  std::unique_ptr<SceneBuilder> scene_builder_;
  std::vector<uint32_t> scene_channels_;  // per kSceneChannels entry: the server's channel id

  std::unique_ptr<dds::Reader<msgs::semantic::SemanticMeshPubSubType>> mesh_reader_;
  std::unique_ptr<dds::Reader<msgs::vehicle::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msgs::sensor::CameraViewPubSubType>> camera_reader_;
  std::unique_ptr<dds::Reader<msgs::mission::MissionStatusPubSubType>> status_reader_;
  std::unique_ptr<dds::Reader<msgs::vehicle::PathCommandPubSubType>> command_reader_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapSnapshotPubSubType>> snapshot_reader_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapUpdatePubSubType>> update_reader_;
};

}  // namespace swap::foxglove
