#include "foxglove/scene_builder.hpp"

#include "foxglove/scene.hpp"
#include "foxglove_msgs/foxglovePubSubTypes.h"

namespace swap::foxglove {

void SceneBuilder::onMesh(const msgs::semantic::SemanticMesh& mesh) {
  std::lock_guard<std::mutex> lock(mutex_);
  meshes_[mesh.semantic_id()] = mesh;
}

void SceneBuilder::onVehicle(const msgs::vehicle::VehicleState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  vehicle_ = state;
}

void SceneBuilder::onCamera(const msgs::sensor::CameraView& view) {
  std::lock_guard<std::mutex> lock(mutex_);
  camera_ = view;
}

void SceneBuilder::onStatus(const msgs::mission::MissionStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = status;
  paths_changed_ = true;
}

void SceneBuilder::onPathCommand(const msgs::vehicle::PathCommand& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  planned_ = command.mode() == msgs::vehicle::PATH_HOLD ? std::vector<msgs::vehicle::Waypoint>{} : command.waypoints();
  paths_changed_ = true;
}

void SceneBuilder::onSnapshot(const msgs::mapping::MapSnapshot& snapshot) { map_.applySnapshot(snapshot); }
void SceneBuilder::onUpdate(const msgs::mapping::MapUpdate& update) { map_.applyUpdate(update); }

std::vector<SceneBuilder::Message> SceneBuilder::step(uint64_t now_ns, const std::vector<bool>& wanted) {
  enum { kMeshes, kPaths, kCamera, kMap, kTf };
  const auto want = [&](std::size_t i) { return i < wanted.size() && wanted[i]; };
  std::vector<Message> out;
  const auto wall = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (want(kTf) && vehicle_) out.push_back({kTf, cdrBytes<::foxglove::FrameTransformPubSubType>(bodyFrame(*vehicle_, now_ns))});
  if (want(kTf) && camera_) out.push_back({kTf, cdrBytes<::foxglove::FrameTransformPubSubType>(cameraFrame(*camera_, now_ns))});
  if (want(kCamera) && camera_) {
    ::foxglove::SceneUpdate u;
    u.entities().push_back(frustumEntity(*camera_, now_ns));
    out.push_back({kCamera, cdrBytes<::foxglove::SceneUpdatePubSubType>(u)});
  }
  if (want(kPaths) && status_ && paths_changed_) {
    out.push_back({kPaths, cdrBytes<::foxglove::SceneUpdatePubSubType>(pathsUpdate(*status_, planned_, now_ns))});
    paths_changed_ = false;
  }
  if (want(kMeshes)) {
    const bool resend = wall - last_mesh_resend_ > std::chrono::duration<double>(params_.mesh_resend_s);
    if (resend) last_mesh_resend_ = wall;
    ::foxglove::SceneUpdate u;
    for (const auto& [id, mesh] : meshes_) {
      const auto sent = sent_revision_.find(id);
      if (!resend && sent != sent_revision_.end() && sent->second == mesh.revision()) continue;
      sent_revision_[id] = mesh.revision();
      u.entities().push_back(meshEntity(mesh, now_ns));
    }
    if (!u.entities().empty()) out.push_back({kMeshes, cdrBytes<::foxglove::SceneUpdatePubSubType>(u)});
  }
  if (want(kMap) && map_.ready() && wall - last_map_ >= std::chrono::duration<double>(params_.map_period_s) &&
      (params_.map_unchanged_too || map_.seq() != map_seq_sent_)) {
    last_map_ = wall;
    map_seq_sent_ = map_.seq();
    map_.read([&](const octomap::OcTree& tree) {
      out.push_back({kMap, cdrBytes<::foxglove::PointCloudPubSubType>(occupiedCloud(tree, params_.max_map_points, now_ns))});
    });
  }
  return out;
}

}  // namespace swap::foxglove
