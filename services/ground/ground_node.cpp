#include "ground/ground_node.hpp"

#include <spdlog/spdlog.h>

#include "dds/mission_command.hpp"
#include "ground/recording_loader.hpp"
#include "ground/report_loader.hpp"
#include "mcap/mcap.hpp"

namespace swap::ground {

GroundNodeParams GroundNodeParams::fromConfig(const core::Config& config) {
  GroundNodeParams p;
  p.web.bind_address = config.getString("bind_address", "127.0.0.1");
  p.web.port = static_cast<int>(config.getInt("http_port", 8080, {0, 65535}));
  p.web.web_root = findWebRoot(config.getString("web_root", ""));
  p.web.max_body_bytes = static_cast<size_t>(config.getInt("max_body_bytes", 4096, {64, 1 << 20}));
  p.web.allowed_hosts = config.getStrings("allowed_hosts", {});
  p.web.max_event_streams = static_cast<int>(config.getInt("max_event_streams", 4, {1, 6}));
  p.replay = config.getString("replay", "");
  p.command_timeout_s = config.getDouble("command_timeout_s", 5.0, {0.1, 60});
  p.operator_identity = config.getString("operator_identity", "");
  p.limits.max_voxels = static_cast<size_t>(config.getInt("max_voxels", 200000, {1, 5000000}));
  p.limits.max_series_points = static_cast<size_t>(config.getInt("max_series_points", 400, {10, 100000}));
  p.limits.heartbeat_timeout_s = config.getDouble("heartbeat_timeout_s", 2.0, {0.1, 60});
  if (!std::filesystem::exists(p.web.web_root / "index.html"))
    config.fail("web_root", "no index.html in " + p.web.web_root.string() + " (is swap_ground's page built?)");
  if (!p.replay.empty() && !std::filesystem::is_directory(p.replay) && !std::filesystem::is_regular_file(p.replay))
    config.fail("replay", p.replay + " is neither a report directory nor a recording");
  return p;
}

std::filesystem::path findWebRoot(const std::string& configured) {
  if (!configured.empty()) return configured;
  const auto installed = core::dataDir() / "web";
  if (std::filesystem::exists(installed / "index.html")) return installed;
  return core::dataDir().parent_path() / "swap-web";  // dataDir() is lexical: <bin>/../share/swap
}

GroundNode::GroundNode(dds::Service& service, const core::Config& config)
    : service_(service), params_(GroundNodeParams::fromConfig(config)), view_(params_.limits) {
  if (!params_.replay.empty() && std::filesystem::is_regular_file(params_.replay)) {
    replayRecording(config);
  } else if (!params_.replay.empty()) {
    const auto load = loadReport(params_.replay, view_);
    for (const auto& p : load.problems) spdlog::warn("replay: skipped {}", p);
    spdlog::info("replay of {}: {} files loaded", params_.replay, load.loaded.size());
    command_unavailable_ = "replay of a finished mission: no mission to command";
  } else {
    subscribe();
  }
  web_ = std::make_unique<WebServer>(params_.web, view_,
                                     [this](const std::string& command) { return sendCommand(command); });
  // The test and the operator read the actual port here (http_port 0 picks a free one).
  spdlog::info("listening on http://{}:{}/ (web root {})", params_.web.bind_address, web_->port(),
               params_.web.web_root.string());
  service_.setStatus("serving on port " + std::to_string(web_->port()) + (params_.replay.empty() ? "" : " (replay)"));
}

GroundNode::~GroundNode() { web_.reset(); }

void GroundNode::replayRecording(const core::Config& config) {
  try {
    const auto load = loadRecording(params_.replay, view_);
    if (!load.truncated.empty()) spdlog::warn("replay: the recording is {}; shown up to it", load.truncated);
    if (!load.stopped.empty()) spdlog::warn("replay: {}; shown up to it", load.stopped);
    if (load.refused) spdlog::warn("replay: {} samples refused (first: {})", load.refused, load.first_refusal);
    spdlog::info("replay of recording {}: {} samples shown, {} of topics the page does not show", params_.replay,
                 load.fed, load.skipped);
  } catch (const mcap::Error& e) {
    config.fail("replay", e.what());
  }
  command_unavailable_ = "replay of a recorded mission: no mission to command";
}

void GroundNode::subscribe() {
  auto& p = service_.participant();
  using dds::fdds::SampleInfo;
  status_reader_ = std::make_unique<dds::Reader<msgs::mission::MissionStatusPubSubType>>(
      p, dds::topics::kMissionStatus, [this](const msgs::mission::MissionStatus& s, const SampleInfo&) {
        view_.onStatus(s);
        std::lock_guard<std::mutex> lock(reply_mutex_);
        if (awaited_command_ != 0 && s.last_command().command_id() == awaited_command_) {
          reply_ = s.last_command();
          replied_.notify_all();
        }
      });
  vehicle_reader_ = std::make_unique<dds::Reader<msgs::vehicle::VehicleStatePubSubType>>(
      p, dds::topics::kVehicleState,
      [this](const msgs::vehicle::VehicleState& v, const SampleInfo&) { view_.onVehicle(v); });
  metrics_reader_ = std::make_unique<dds::Reader<msgs::eval::EvalMetricsPubSubType>>(
      p, dds::topics::kEvalMetrics, [this](const msgs::eval::EvalMetrics& m, const SampleInfo&) { view_.onMetrics(m); });
  health_reader_ = std::make_unique<dds::Reader<msgs::health::HeartbeatPubSubType>>(
      p, dds::topics::kHealth, [this](const msgs::health::Heartbeat& h, const SampleInfo&) {
        view_.onHeartbeat(h, std::chrono::steady_clock::now());
      });
  meshes_reader_ = std::make_unique<dds::Reader<msgs::semantic::SemanticMeshPubSubType>>(
      p, dds::topics::kSemanticMesh, [this, &p](const msgs::semantic::SemanticMesh& m, const SampleInfo& info) {
        if (const auto why = view_.onMesh(m); !why.empty())
          p.reject(dds::topics::kSemanticMesh.name, p.senderIdentity(info), why);
      });
  snapshot_reader_ = std::make_unique<dds::Reader<msgs::mapping::MapSnapshotPubSubType>>(
      p, dds::topics::kMapSnapshot, [this, &p](const msgs::mapping::MapSnapshot& s, const SampleInfo& info) {
        if (const auto why = view_.onMapSnapshot(s); !why.empty())
          p.reject(dds::topics::kMapSnapshot.name, p.senderIdentity(info), why);
      });
  update_reader_ = std::make_unique<dds::Reader<msgs::mapping::MapUpdatePubSubType>>(
      p, dds::topics::kMapUpdate, [this, &p](const msgs::mapping::MapUpdate& u, const SampleInfo& info) {
        if (const auto why = view_.onMapUpdate(u); !why.empty())
          p.reject(dds::topics::kMapUpdate.name, p.senderIdentity(info), why);
      });
  // Optional parts: config/security/access.yaml may grant an identity neither the planner's
  // results nor mission commands (a ground identity: no commands, an operator's are needed).
  // Without them the page shows no planned path, or its command buttons answer 403; the rest works.
  try {
    plans_reader_ = std::make_unique<dds::Reader<msgs::planner::PlanResultPubSubType>>(
        p, dds::topics::kPlanResult,
        [this](const msgs::planner::PlanResult& r, const SampleInfo&) { view_.onPlan(r); });
  } catch (const std::runtime_error& e) {
    spdlog::warn("no planned paths: {}", e.what());
  }
  auto& commander = this->commander();  // a missing or invalid operator identity stops the service (exit 2)
  try {
    commands_ = std::make_unique<dds::Writer<msgs::mission::MissionCommandPubSubType>>(commander, dds::topics::kMissionCommand);
  } catch (const std::runtime_error& e) {
    command_unavailable_ = "this identity may not send mission commands" +
                           std::string(p.secure() && params_.operator_identity.empty()
                                           ? " (set operator_identity to an operator's identity)"
                                           : "");
    spdlog::warn("no mission commands: {}", e.what());
  }
}

// Under DDS-Security the page's commands go out as an operator's identity of their own (a ground
// identity may read the mission but not command it); the supervisor names that identity.
dds::Participant& GroundNode::commander() {
  auto& p = service_.participant();
  if (!p.secure() || params_.operator_identity.empty()) return p;
  dds::ParticipantOptions o;
  o.name = "swap_ground";
  o.domain = p.domain();
  o.identity = params_.operator_identity;
  o.identity_from_environment = false;
  operator_ = std::make_unique<dds::Participant>(o);
  spdlog::info("the page's mission commands go out as identity {}", params_.operator_identity);
  return *operator_;
}

CommandOutcome GroundNode::sendCommand(const std::string& command) {
  CommandOutcome out;
  if (!command_unavailable_.empty()) {
    out.http_status = params_.replay.empty() ? 403 : 409;
    out.reason = command_unavailable_;
    return out;
  }
  std::lock_guard<std::mutex> one_at_a_time(command_mutex_);
  if (commands_->matchedReaders() == 0) {
    out.http_status = 503;
    out.reason = "no supervisor accepts mission commands";
    return out;
  }
  const auto c = dds::missionCommand(dds::missionCommandKinds().at(command), "swap_ground");
  const uint64_t id = c.command_id();
  {
    std::lock_guard<std::mutex> lock(reply_mutex_);
    awaited_command_ = id;
    reply_.reset();
  }
  out.command_id = id;
  std::unique_lock<std::mutex> lock(reply_mutex_);
  const auto timeout = std::chrono::duration<double>(params_.command_timeout_s);
  if (!dds::sendUntilAnswered(*commands_, c, lock, replied_, [&] { return reply_.has_value(); }, timeout)) {
    awaited_command_ = 0;
    out.http_status = 504;
    out.reason = "the supervisor did not answer within " + std::to_string(static_cast<int>(params_.command_timeout_s)) + " s";
    return out;
  }
  awaited_command_ = 0;
  out.accepted = reply_->accepted();
  out.reason = reply_->reason();
  out.issuer = reply_->issuer();
  return out;
}

}  // namespace swap::ground
