#pragma once
// The DDS node of swap_ground: feeds MissionView from swap's topics (live) or a report directory
// (replay), serves the web page (WebServer) and sends the page's mission commands as swapctl does.

#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "core/config.hpp"
#include "core/log.hpp"
#include "dds/endpoints.hpp"
#include "dds/service.hpp"
#include "ground/mission_view.hpp"
#include "ground/web_server.hpp"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap::ground {

struct GroundNodeParams {
  WebServerParams web;
  std::string replay;                  ///< report directory or MCAP recording to serve instead of live data ("" = live)
  double command_timeout_s = 5.0;      ///< [s wall] wait this long for the supervisor's answer
  std::string operator_identity;       ///< under DDS-Security: the identity the page's commands use ("" = the service's)
  ViewLimits limits;

  static GroundNodeParams fromConfig(const core::Config& config);
};

/// The web root: `configured` if set, else <data dir>/web (installed), else the build tree's
/// share/swap-web (the data dir of a build tree is the source's config/, the page is built).
std::filesystem::path findWebRoot(const std::string& configured);

class GroundNode : public dds::Node {
 public:
  GroundNode(dds::Service& service, const core::Config& config);
  ~GroundNode() override;

 private:
  void subscribe();
  void replayRecording(const core::Config& config);
  CommandOutcome sendCommand(const std::string& command);
  dds::Participant& commander();

  dds::Service& service_;
  GroundNodeParams params_;
  MissionView view_;

  // Commands: one at a time, answered through MissionStatus.last_command.
  std::mutex command_mutex_;
  std::mutex reply_mutex_;
  std::condition_variable replied_;
  uint64_t awaited_command_ = 0;
  std::optional<msgs::mission::CommandReply> reply_;
  std::string command_unavailable_;  // why commands cannot be sent at all ("" = they can)

  std::unique_ptr<dds::Participant> operator_;  // the page's commands' own identity (operator_identity)
  std::unique_ptr<dds::Writer<msgs::mission::MissionCommandPubSubType>> commands_;
  std::unique_ptr<dds::Reader<msgs::mission::MissionStatusPubSubType>> status_reader_;
  std::unique_ptr<dds::Reader<msgs::vehicle::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msgs::eval::EvalMetricsPubSubType>> metrics_reader_;
  std::unique_ptr<dds::Reader<msgs::health::HeartbeatPubSubType>> health_reader_;
  std::unique_ptr<dds::Reader<msgs::semantic::SemanticMeshPubSubType>> meshes_reader_;
  std::unique_ptr<dds::Reader<msgs::planner::PlanResultPubSubType>> plans_reader_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapSnapshotPubSubType>> snapshot_reader_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapUpdatePubSubType>> update_reader_;
  std::unique_ptr<WebServer> web_;  // last: stopped first, before the readers it reads through
};

}  // namespace swap::ground
