#include "foxglove/foxglove_node.hpp"

#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include "dds/mission_command.hpp"

#include "core/clock.hpp"
#include "dds/topics.hpp"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/idl_schemas.hpp"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/simPubSubTypes.h"

namespace swap::foxglove {
namespace {

// Unix time, as Foxglove and MCAP readers expect it.
uint64_t unixNs() {
  static const core::WallClock wall;
  return wall.now();
}

ChannelInfo channelOf(const std::string& topic, const std::string& type) {
  ChannelInfo c;
  c.topic = topic;
  c.schema_name = type;
  c.schema = std::string(msgs::idlSchema(type));
  return c;
}

}  // namespace

FoxgloveNodeParams FoxgloveNodeParams::fromConfig(const core::Config& config) {
  FoxgloveNodeParams p;
  p.server.address = config.getString("address");
  p.server.port = static_cast<uint16_t>(config.getInt("port", {0, 65535}));
  p.server.send_buffer_limit = static_cast<std::size_t>(config.getDouble("send_buffer_limit_mb", {0.1, 1024}) * 1e6);
  p.server.max_clients = static_cast<std::size_t>(config.getInt("max_clients", {1, 64}));
  p.scene_rate_hz = config.getDouble("scene_rate_hz", {0.1, 50});
  p.commands = config.getBool("commands");
  p.server.client_publish = p.commands;
  p.scene.mesh_resend_s = config.getDouble("mesh_resend_s", {0.5, 600});
  p.scene.map_period_s = config.getDouble("map_period_s", {0.1, 600});
  p.scene.max_map_points = static_cast<std::size_t>(config.getInt("max_map_points", {1, 10000000}));
  return p;
}

FoxgloveNode::FoxgloveNode(dds::Service& service, const core::Config& config)
    : service_(service), params_(FoxgloveNodeParams::fromConfig(config)) {
  if (params_.commands) {
    try {
      commands_ = std::make_unique<dds::Writer<msgs::mission::MissionCommandPubSubType>>(service_.participant(),
                                                                                        dds::topics::kMissionCommand);
    } catch (const std::runtime_error& e) {
      commands_unavailable_ = "this identity may not send mission commands";
      spdlog::warn("commands from Foxglove are on, but: {}", e.what());
    }
  }
  try {
    server_ = std::make_unique<Server>(params_.server, [this](const ClientMessage& m) { return onClientMessage(m); });
  } catch (const std::runtime_error& e) {
    config.fail("port", e.what());
  }
  scene_builder_ = std::make_unique<SceneBuilder>(params_.scene);
  for (const auto& c : kSceneChannels) scene_channels_.push_back(server_->addChannel(channelOf(c.topic, c.schema_name)));
  forwardTopics();
  subscribeScene();
  // The test and the operator read the actual port here (port 0 picks a free one).
  spdlog::info("Foxglove WebSocket server on ws://{}:{} (open it in Foxglove: Open connection, Foxglove WebSocket)",
               params_.server.address, server_->port());
  service_.setStatus("serving on port " + std::to_string(server_->port()));
}

FoxgloveNode::~FoxgloveNode() {
  // Readers first: their callbacks publish through the server.
  mesh_reader_.reset(), vehicle_reader_.reset(), camera_reader_.reset(), status_reader_.reset();
  command_reader_.reset(), snapshot_reader_.reset(), update_reader_.reset();
  raw_readers_.clear();
  wire_.reset();
  server_.reset();
}

std::chrono::milliseconds FoxgloveNode::period() const {
  return std::chrono::milliseconds(static_cast<int64_t>(1000.0 / params_.scene_rate_hz));
}

// Every topic as it is on the wire, to the clients subscribed to it.
void FoxgloveNode::forwardTopics() {
  dds::ParticipantOptions options;
  options.name = "swap_foxglove";
  options.domain = service_.participant().domain();
  wire_ = std::make_unique<dds::Participant>(options);
  auto& p = *wire_;
  dds::topics::forEach([&](const auto& spec) {
    const auto type = dds::rawTypeOf<typename std::decay_t<decltype(spec)>::PubSubType>();
    const uint32_t channel = server_->addChannel(channelOf(std::string(spec.name), type.name));
    raw_readers_.push_back(std::make_unique<dds::RawReader>(
        p, spec.name, spec.qos, type, [this, channel](const dds::RawSample& s, const dds::fdds::SampleInfo&) {
          if (server_->subscribed(channel)) server_->publish(channel, unixNs(), s.bytes.data(), s.bytes.size());
        }));
  });
}

void FoxgloveNode::subscribeScene() {
  auto& p = service_.participant();
  using dds::fdds::SampleInfo;
  auto& b = *scene_builder_;
  mesh_reader_ = std::make_unique<dds::Reader<msgs::semantic::SemanticMeshPubSubType>>(
      p, dds::topics::kSemanticMesh, [&b](const msgs::semantic::SemanticMesh& m, const SampleInfo&) { b.onMesh(m); });
  vehicle_reader_ = std::make_unique<dds::Reader<msgs::vehicle::VehicleStatePubSubType>>(
      p, dds::topics::kVehicleState,
      [&b](const msgs::vehicle::VehicleState& v, const SampleInfo&) { b.onVehicle(v); });
  camera_reader_ = std::make_unique<dds::Reader<msgs::sensor::CameraViewPubSubType>>(
      p, dds::topics::kCamera, [&b](const msgs::sensor::CameraView& v, const SampleInfo&) { b.onCamera(v); });
  status_reader_ = std::make_unique<dds::Reader<msgs::mission::MissionStatusPubSubType>>(
      p, dds::topics::kMissionStatus, [this, &b](const msgs::mission::MissionStatus& s, const SampleInfo&) {
        {
          std::lock_guard<std::mutex> lock(pending_mutex_);
          if (pending_ && s.last_command().command_id() == pending_->command.command_id()) pending_.reset();
        }
        b.onStatus(s);
      });
  command_reader_ = std::make_unique<dds::Reader<msgs::vehicle::PathCommandPubSubType>>(
      p, dds::topics::kVehicleCommand,
      [&b](const msgs::vehicle::PathCommand& c, const SampleInfo&) { b.onPathCommand(c); });
  snapshot_reader_ = std::make_unique<dds::Reader<msgs::mapping::MapSnapshotPubSubType>>(
      p, dds::topics::kMapSnapshot,
      [&b](const msgs::mapping::MapSnapshot& s, const SampleInfo&) { b.onSnapshot(s); });
  update_reader_ = std::make_unique<dds::Reader<msgs::mapping::MapUpdatePubSubType>>(
      p, dds::topics::kMapUpdate, [&b](const msgs::mapping::MapUpdate& u, const SampleInfo&) { b.onUpdate(u); });
}

void FoxgloveNode::resendPending() {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  if (!pending_ || !commands_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now >= pending_->deadline) {
    spdlog::warn("mission command {} unanswered after 10 s", pending_->command.command_id());
    pending_.reset();
  } else if (now >= pending_->next) {
    commands_->write(pending_->command);
    pending_->next = now + std::chrono::seconds(1);
  }
}

void FoxgloveNode::step() {
  resendPending();
  const uint64_t now = unixNs();
  std::vector<bool> wanted;
  for (const uint32_t id : scene_channels_) wanted.push_back(server_->subscribed(id));
  for (const auto& m : scene_builder_->step(now, wanted))
    server_->publish(scene_channels_[m.channel], now, m.bytes.data(), m.bytes.size());
}

// A mission command from a Foxglove client, under the page's rules: an explicit confirmation
// (the command repeated in "confirm"), sent with this process's identity, answered at once with
// what was sent; the supervisor's reply comes in swap/mission/status.last_command.
ClientAnswer FoxgloveNode::onClientMessage(const ClientMessage& m) {
  const auto& kinds = dds::missionCommandKinds();
  if (m.topic != "/swap/command") return {"only /swap/command takes messages", true};
  const auto j = nlohmann::json::parse(m.payload, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("command") || !j["command"].is_string() ||
      !kinds.count(j["command"].get<std::string>()))
    return {"a command is {\"command\": \"start|pause|resume|abort|home\", \"confirm\": the same}", true};
  const std::string command = j["command"];
  if (!j.contains("confirm") || j["confirm"] != command)
    return {"not sent: confirm it with \"confirm\": \"" + command + "\"", true};
  if (!commands_) return {"not sent: " + commands_unavailable_, true};
  if (commands_->matchedReaders() == 0) return {"not sent: no supervisor accepts mission commands", true};
  const auto c = dds::missionCommand(kinds.at(command), "swap_foxglove");
  const uint64_t id = c.command_id();
  if (!commands_->write(c)) return {"not sent: the command could not be written", true};
  {
    const auto t = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(pending_mutex_);
    pending_ = Pending{c, t + std::chrono::seconds(1), t + std::chrono::seconds(10)};
  }
  spdlog::info("mission command {} (id {}) from a Foxglove client", command, id);
  return {"sent " + command + " (command " + std::to_string(id) + "); the supervisor answers in swap/mission/status",
          false};
}

}  // namespace swap::foxglove
