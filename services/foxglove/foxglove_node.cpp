#include "foxglove/foxglove_node.hpp"

#include <spdlog/spdlog.h>

#include "dds/topics.hpp"
#include "foxglove/scene.hpp"
#include "foxglove_msgs/foxglovePubSubTypes.h"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/idl_schemas.hpp"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/simPubSubTypes.h"

namespace swap::foxglove {
namespace {

uint64_t unixNs() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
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
  p.mesh_resend_s = config.getDouble("mesh_resend_s", {0.5, 600});
  p.map_period_s = config.getDouble("map_period_s", {0.1, 600});
  p.max_map_points = static_cast<std::size_t>(config.getInt("max_map_points", {1, 10000000}));
  return p;
}

FoxgloveNode::FoxgloveNode(dds::Service& service, const core::Config& config)
    : service_(service), params_(FoxgloveNodeParams::fromConfig(config)) {
  try {
    server_ = std::make_unique<Server>(params_.server);
  } catch (const std::runtime_error& e) {
    config.fail("port", e.what());
  }
  scene_.meshes = server_->addChannel(channelOf("/scene/meshes", "foxglove::SceneUpdate"));
  scene_.paths = server_->addChannel(channelOf("/scene/paths", "foxglove::SceneUpdate"));
  scene_.camera = server_->addChannel(channelOf("/scene/camera", "foxglove::SceneUpdate"));
  scene_.map = server_->addChannel(channelOf("/scene/map", "foxglove::PointCloud"));
  scene_.tf = server_->addChannel(channelOf("/tf", "foxglove::FrameTransform"));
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
  mesh_reader_ = std::make_unique<dds::Reader<msgs::semantic::SemanticMeshPubSubType>>(
      p, dds::topics::kSemanticMesh, [this](const msgs::semantic::SemanticMesh& m, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        meshes_[m.semantic_id()] = m;
      });
  vehicle_reader_ = std::make_unique<dds::Reader<msgs::vehicle::VehicleStatePubSubType>>(
      p, dds::topics::kVehicleState, [this](const msgs::vehicle::VehicleState& v, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        vehicle_ = v;
      });
  camera_reader_ = std::make_unique<dds::Reader<msgs::sensor::CameraViewPubSubType>>(
      p, dds::topics::kCamera, [this](const msgs::sensor::CameraView& v, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        camera_ = v;
      });
  status_reader_ = std::make_unique<dds::Reader<msgs::mission::MissionStatusPubSubType>>(
      p, dds::topics::kMissionStatus, [this](const msgs::mission::MissionStatus& s, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        status_ = s;
        paths_changed_ = true;
      });
  command_reader_ = std::make_unique<dds::Reader<msgs::vehicle::PathCommandPubSubType>>(
      p, dds::topics::kVehicleCommand, [this](const msgs::vehicle::PathCommand& c, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        planned_ = c.mode() == msgs::vehicle::PATH_HOLD ? std::vector<msgs::vehicle::Waypoint>{} : c.waypoints();
        paths_changed_ = true;
      });
  snapshot_reader_ = std::make_unique<dds::Reader<msgs::mapping::MapSnapshotPubSubType>>(
      p, dds::topics::kMapSnapshot,
      [this](const msgs::mapping::MapSnapshot& s, const SampleInfo&) { map_.applySnapshot(s); });
  update_reader_ = std::make_unique<dds::Reader<msgs::mapping::MapUpdatePubSubType>>(
      p, dds::topics::kMapUpdate, [this](const msgs::mapping::MapUpdate& u, const SampleInfo&) { map_.applyUpdate(u); });
}

void FoxgloveNode::step() {
  const uint64_t now = unixNs();
  std::vector<uint8_t> tf_body, tf_camera, frustum, paths;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (vehicle_) tf_body = cdrBytes<::foxglove::FrameTransformPubSubType>(bodyFrame(*vehicle_, now));
    if (camera_) {
      tf_camera = cdrBytes<::foxglove::FrameTransformPubSubType>(cameraFrame(*camera_, now));
      ::foxglove::SceneUpdate u;
      u.entities().push_back(frustumEntity(*camera_, now));
      frustum = cdrBytes<::foxglove::SceneUpdatePubSubType>(u);
    }
    if (status_ && (paths_changed_ || server_->subscribed(scene_.paths))) {
      paths = cdrBytes<::foxglove::SceneUpdatePubSubType>(pathsUpdate(*status_, planned_, now));
      paths_changed_ = false;
    }
  }
  for (const auto* tf : {&tf_body, &tf_camera})
    if (!tf->empty()) server_->publish(scene_.tf, now, tf->data(), tf->size());
  if (!frustum.empty()) server_->publish(scene_.camera, now, frustum.data(), frustum.size());
  if (!paths.empty()) server_->publish(scene_.paths, now, paths.data(), paths.size());
  publishMeshes(now);
  publishMap(now);
}

// A mesh when it changed, and all of them every mesh_resend_s for clients that joined since.
void FoxgloveNode::publishMeshes(uint64_t now_ns) {
  if (!server_->subscribed(scene_.meshes)) return;
  const auto wall = std::chrono::steady_clock::now();
  const bool resend = wall - last_mesh_resend_ > std::chrono::duration<double>(params_.mesh_resend_s);
  if (resend) last_mesh_resend_ = wall;
  ::foxglove::SceneUpdate u;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [id, mesh] : meshes_) {
      if (!resend && sent_revision_[id] == mesh.revision()) continue;
      sent_revision_[id] = mesh.revision();
      u.entities().push_back(meshEntity(mesh, now_ns));
    }
  }
  if (u.entities().empty()) return;
  const auto bytes = cdrBytes<::foxglove::SceneUpdatePubSubType>(u);
  server_->publish(scene_.meshes, now_ns, bytes.data(), bytes.size());
}

void FoxgloveNode::publishMap(uint64_t now_ns) {
  const auto wall = std::chrono::steady_clock::now();
  if (!server_->subscribed(scene_.map) || !map_.ready() ||
      wall - last_map_ < std::chrono::duration<double>(params_.map_period_s))
    return;
  last_map_ = wall;
  std::vector<uint8_t> bytes;
  map_.read([&](const octomap::OcTree& tree) {
    bytes = cdrBytes<::foxglove::PointCloudPubSubType>(occupiedCloud(tree, params_.max_map_points, now_ns));
  });
  server_->publish(scene_.map, now_ns, bytes.data(), bytes.size());
}

}  // namespace swap::foxglove
