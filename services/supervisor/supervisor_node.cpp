#include "supervisor/supervisor_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/params.hpp"

namespace swap::supervisor {

namespace {

std::string checkpointPath(const std::string& dir) { return (std::filesystem::path(dir) / "mission.json").string(); }

// The supervisor's enums are the IDL's, value for value (pinned in mission_types.cpp); the wire
// check has refused any value beyond the declared ones before a sample gets here.
msgs::planner::Behaviour behaviourMsg(Behaviour b) { return static_cast<msgs::planner::Behaviour>(b); }
PlanStatus statusOf(msgs::planner::PlanStatus s) { return static_cast<PlanStatus>(s); }
msgs::mission::MissionMode modeMsg(Mode m) { return static_cast<msgs::mission::MissionMode>(m); }
msgs::mission::SemanticPhase phaseMsg(SemanticPhase p) { return static_cast<msgs::mission::SemanticPhase>(p); }

msgs::vehicle::Waypoint waypointOf(const FlownPose& p) {
  msgs::vehicle::Waypoint w;
  w.x(p.x);
  w.y(p.y);
  w.z(p.z);
  w.yaw(p.yaw);
  w.camera_pitch(p.camera_pitch);
  return w;
}

std::vector<msgs::vehicle::Waypoint> waypointsOf(const std::vector<FlownPose>& poses) {
  std::vector<msgs::vehicle::Waypoint> out;
  out.reserve(poses.size());
  for (const auto& p : poses) out.push_back(waypointOf(p));
  return out;
}

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

SupervisorNodeParams SupervisorNodeParams::fromConfig(const core::Config& c) {
  SupervisorNodeParams p;
  auto& m = p.mission;
  // The mission's ranges are Params::validate()'s, declared once there and checked below.
  m.exploration_time_s = c.getDouble("exploration_time_s");
  m.hole_coverage_time_s = c.getDouble("hole_coverage_time_s");
  m.mission_time_budget_s = c.getDouble("mission_time_budget_s");
  m.return_home_reserve_s = c.getDouble("return_home_reserve_s");
  m.homing_speed_mps = c.getDouble("homing_speed_mps");
  m.hold_timeout_s = c.getDouble("hold_timeout_s");
  m.planner_timeout_s = c.getDouble("planner_timeout_s");
  m.planning_time_budget_s = c.getDouble("planning_time_budget_s");
  m.max_consecutive_failures = c.getCount("max_consecutive_failures");
  m.map_not_ready_timeout_s = c.getDouble("map_not_ready_timeout_s");
  m.min_semantic_faces = c.getCount("min_semantic_faces");
  m.inspected_share_complete = c.getDouble("inspected_share_complete");
  m.max_inspection_passes = c.getCount("max_inspection_passes");
  m.min_inspection_pass_gain = c.getDouble("min_inspection_pass_gain");
  m.max_residual_sweeps = c.getCount("max_residual_sweeps");
  m.max_residual_hole_passes = c.getCount("max_residual_hole_passes");
  m.min_sweep_time_s = c.getDouble("min_sweep_time_s");
  m.final_sweep = c.getBool("final_sweep");
  m.sweep_on_while_budget_left = c.getDouble("sweep_on_while_budget_left");
  m.mesh_wait_s = c.getDouble("mesh_wait_s");
  m.min_sighted_points = c.getCount("min_sighted_points");
  core::validateConfig(c, [&] { m.validate(); });
  p.auto_start = c.getBool("auto_start");
  p.exit_when_done = c.getBool("exit_when_done");
  p.heartbeat_timeout_s = c.getDouble("heartbeat_timeout_s", {0.1, 600});
  p.planner_service = c.getString("services.planner");
  p.mapping_service = c.getString("services.mapping");
  p.vehicle_service = c.getString("services.vehicle");
  p.takeoff_altitude_m = c.getDouble("takeoff_altitude_m", {0.3, 100});
  p.takeoff_timeout_s = c.getDouble("takeoff_timeout_s", {1, 600});
  p.fixed_compute_charge = c.getChoice("compute_charge", {"measured", "fixed"}) == "fixed";
  p.fixed_charge_s[int(Behaviour::kExploration)] = c.getDouble("fixed_charge_s.exploration", {0, 600});
  p.fixed_charge_s[int(Behaviour::kHoleCoverage)] = c.getDouble("fixed_charge_s.hole_coverage", {0, 600});
  p.fixed_charge_s[int(Behaviour::kInspection)] = c.getDouble("fixed_charge_s.inspection", {0, 600});
  p.fixed_charge_s[int(Behaviour::kReturnHome)] = c.getDouble("fixed_charge_s.return_home", {0, 600});
  p.state_dir = c.getString("state_dir", "");
  p.checkpoint_period_s = c.getDouble("checkpoint_period_s", {0.01, 3600});
  if (c.getBool("exploration_only", false)) {
    // The baselines (GBPlanner, GBPlannerMod) explore for the whole mission: no semantic behaviours.
    m.exploration_time_s = m.mission_time_budget_s;
    m.min_semantic_faces = std::numeric_limits<uint32_t>::max();
    m.mesh_wait_s = 0;
  }
  return p;
}

SupervisorNode::SupervisorNode(dds::Service& service, const core::Config& config)
    : service_(service), params_(SupervisorNodeParams::fromConfig(config)), machine_(params_.mission) {
  auto& dp = service.participant();
  using dds::fdds::SampleInfo;
  requests_ = std::make_unique<dds::Writer<msgs::planner::PlanRequestPubSubType>>(dp, dds::topics::kPlanRequest);
  paths_ = std::make_unique<dds::Writer<msgs::vehicle::PathCommandPubSubType>>(dp, dds::topics::kVehicleCommand);
  status_ = std::make_unique<dds::Writer<msgs::mission::MissionStatusPubSubType>>(dp, dds::topics::kMissionStatus);
  results_reader_ = std::make_unique<dds::Reader<msgs::planner::PlanResultPubSubType>>(
      dp, dds::topics::kPlanResult, [this](const msgs::planner::PlanResult& r, const SampleInfo&) { onResult(r); });
  vehicle_reader_ = std::make_unique<dds::Reader<msgs::vehicle::VehicleStatePubSubType>>(
      dp, dds::topics::kVehicleState,
      [this](const msgs::vehicle::VehicleState& s, const SampleInfo& info) {
        if (params_.vehicle_service == "auto") {
          const auto writer = service_.participant().senderIdentity(info);
          std::lock_guard<std::mutex> lock(mutex_);
          if (writer != "unknown") vehicle_writer_ = writer;
        }
        onVehicle(s);
      });
  meshes_reader_ = std::make_unique<dds::Reader<msgs::semantic::SemanticMeshPubSubType>>(
      dp, dds::topics::kSemanticMesh, [this](const msgs::semantic::SemanticMesh& m, const SampleInfo&) { onMesh(m); });
  // Mapping's semantic points tell which semantics exist before meshing (maybe off-board) has
  // meshed them: exploration does not end in a return home that leaves them behind.
  sightings_reader_ = std::make_unique<dds::Reader<msgs::sensor::SegmentedCloudPubSubType>>(
      dp, dds::topics::kSemanticPoints,
      [this](const msgs::sensor::SegmentedCloud& c, const SampleInfo&) { onSighting(c); });
  commands_reader_ = std::make_unique<dds::Reader<msgs::mission::MissionCommandPubSubType>>(
      dp, dds::topics::kMissionCommand,
      [this](const msgs::mission::MissionCommand& c, const SampleInfo& info) { onCommand(c, info); });
  health_reader_ = std::make_unique<dds::Reader<msgs::health::HeartbeatPubSubType>>(
      dp, dds::topics::kHealth,
      [this](const msgs::health::Heartbeat& hb, const SampleInfo& info) { onBeat(hb, info); });
  metrics_reader_ = std::make_unique<dds::Reader<msgs::eval::EvalMetricsPubSubType>>(
      dp, dds::topics::kEvalMetrics, [this](const msgs::eval::EvalMetrics& m, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        explored_ = m.explored_volume();
      });
}

void SupervisorNode::onResult(const msgs::planner::PlanResult& r) {
  std::lock_guard<std::mutex> lock(mutex_);
  compute_total_ += r.compute_time();
  if (r.behaviour() <= msgs::planner::BEHAVIOUR_RETURN_HOME) compute_by_behaviour_[r.behaviour()] += r.compute_time();
  // The vehicle hovers while the planner thinks: the result takes effect after its compute time.
  const auto behaviour = static_cast<int>(r.behaviour());
  const double charge = params_.fixed_compute_charge ? params_.fixed_charge_s[behaviour] : r.compute_time();
  deferred_.push_back({now() + charge, r});
}

void SupervisorNode::onVehicle(const msgs::vehicle::VehicleState& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  vehicle_ = s;
  const auto& p = s.pose().position();
  path_.add({p.x(), p.y(), p.z(), s.yaw(), s.camera_pitch()});
  if (!home_ && started_) {
    msgs::common::Vec3 h;
    h.x(p.x());
    h.y(p.y());
    h.z(p.z());
    home_ = h;
  }
  apply(machine_.onRobotPosition(now(), {p.x(), p.y(), p.z()}));
  if (takeoff_ && s.path_id() == takeoff_->path_id) return takeoffProgress(s);
  // The vehicle left swap's control: the mission pauses, with the vehicle's reason.
  const bool suspended = s.path_status() == msgs::vehicle::PATH_SUSPENDED;
  if (suspended && !vehicle_suspended_) {
    spdlog::warn("the vehicle is suspended: {}", s.note());
    apply(machine_.onVehicleSuspended(now(), s.note()));
  }
  vehicle_suspended_ = suspended;
  if (s.path_status() == msgs::vehicle::PATH_ARRIVED && s.path_id() != 0 && s.path_id() != arrived_path_) {
    arrived_path_ = s.path_id();
    apply(machine_.onPathProgress(now(), s.path_id(), PathProgress::kArrived));
  } else if (s.path_status() == msgs::vehicle::PATH_REJECTED && s.path_id() != 0 && s.path_id() != arrived_path_) {
    arrived_path_ = s.path_id();
    apply(machine_.onPathProgress(now(), s.path_id(), PathProgress::kRejected));
  }
}

void SupervisorNode::start(double now_s, const msgs::mission::CommandReply& reply) {
  const auto refusal = machine_.refusal(Command::kStart);
  if (!refusal.empty() || !vehicle_ || !vehicle_->landed()) return startMachine(now_s, reply);
  // On the ground: straight up first. The path's first waypoint is where the vehicle stands,
  // raised; the vehicle (a PX4 bridge) arms and climbs to it.
  const auto& p = vehicle_->pose().position();
  msgs::vehicle::Waypoint w;
  w.x(p.x());
  w.y(p.y());
  w.z(p.z() + params_.takeoff_altitude_m);
  w.yaw(vehicle_->yaw());
  w.camera_pitch(0.0);
  takeoff_ = Takeoff{kTakeoffPathIds + ++takeoffs_, now_s, reply};
  spdlog::info("start: the vehicle is on the ground, taking off to {:.1f} m first", w.z());
  sendPath(takeoff_->path_id, {w});
}

void SupervisorNode::startMachine(double now_s, msgs::mission::CommandReply reply) {
  const auto r = machine_.onCommand(now_s, Command::kStart);
  reply.accepted(r.accepted);
  reply.reason(r.accepted ? "" : r.rejection);
  if (r.accepted) {
    started_ = true;
    spdlog::info("mission started");
  } else {
    spdlog::warn("start from {} rejected: {}", reply.issuer(), r.rejection);
  }
  apply(r);
  if (reply.command_id() != 0) {  // a ground command's answer (not an automatic start)
    last_command_ = reply;
    status_due_ = true;
  }
}

void SupervisorNode::takeoffProgress(const msgs::vehicle::VehicleState& s) {
  switch (s.path_status()) {
    case msgs::vehicle::PATH_ARRIVED: {
      auto reply = takeoff_->reply;
      takeoff_.reset();
      spdlog::info("takeoff done: the mission starts");
      return startMachine(now(), reply);
    }
    case msgs::vehicle::PATH_REJECTED:
    case msgs::vehicle::PATH_SUSPENDED:
      return failTakeoff(s.note().empty() ? "the vehicle refused the takeoff" : s.note());
    default: break;
  }
}

void SupervisorNode::failTakeoff(const std::string& why) {
  spdlog::error("start failed: takeoff: {}", why);
  auto reply = takeoff_->reply;
  takeoff_.reset();
  hold();
  if (reply.command_id() == 0) {  // an automatic start tries again, after a while
    next_auto_start_s_ = now() + 10.0;
    return;
  }
  reply.accepted(false);
  reply.reason("takeoff: " + why);
  last_command_ = reply;
  status_due_ = true;
}

void SupervisorNode::autoStart(double now_s, std::string& missing) {
  if (!vehicle_) missing += std::string(missing.empty() ? "" : "; ") + "no vehicle state";
  if (now_s < next_auto_start_s_) missing = "a failed takeoff: trying again shortly";
  if (missing.empty() && !takeoff_) {
    start(now_s, msgs::mission::CommandReply{});
    if (!started_ && !takeoff_) missing = machine_.refusal(Command::kStart);
  }
  if (takeoff_) missing = "taking off";
  if (!started_ && !missing.empty()) waiting_to_start_.record(missing);
}

void SupervisorNode::onMesh(const msgs::semantic::SemanticMesh& m) {
  if (m.vertices().empty() || m.semantic_id() == 0) return;
  SemanticUpdate u;
  u.id = m.semantic_id();
  double x = 0, y = 0, z = 0;
  for (const auto& v : m.vertices()) {
    x += v.x();
    y += v.y();
    z += v.z();
  }
  const double n = static_cast<double>(m.vertices().size());
  u.centroid = {x / n, y / n, z / n};
  u.holes = static_cast<uint32_t>(m.holes().size());
  u.faces = static_cast<uint32_t>(m.faces().size());
  u.inspected_share = m.total_area() > 0 ? std::clamp(m.inspected_area() / m.total_area(), 0.0, 1.0) : 0.0;
  std::lock_guard<std::mutex> lock(mutex_);
  semantic_area_[u.id] = {m.inspected_area(), m.total_area()};
  apply(machine_.onSemanticUpdate(now(), u));
}

void SupervisorNode::onSighting(const msgs::sensor::SegmentedCloud& c) {
  if (c.semantic().size() * 3 != c.xyz().size()) return;  // malformed: mapping never sends it
  std::map<SemanticId, uint32_t> points;
  for (const auto id : c.semantic())
    if (id != 0) ++points[id];
  if (points.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  apply(machine_.onSemanticSighting(now(), points));
}

void SupervisorNode::onCommand(const msgs::mission::MissionCommand& c, const dds::fdds::SampleInfo& info) {
  // Who may send commands is decided by DDS-Security's permissions (only operator identities
  // may write this topic); the issuer recorded is the sender's authenticated identity, never
  // the message's own words.
  const auto issuer = service_.participant().senderIdentity(info);
  std::lock_guard<std::mutex> lock(mutex_);
  // Operator tools write a command again until its answer shows in the status (one written
  // before this reader matched their writer is lost): act on each id once.
  if (std::find(handled_commands_.begin(), handled_commands_.end(), c.command_id()) != handled_commands_.end()) return;
  handled_commands_.push_back(c.command_id());
  if (handled_commands_.size() > 64) handled_commands_.pop_front();
  msgs::mission::CommandReply reply;
  reply.command_id(c.command_id());
  reply.issuer(issuer);
  const auto kind = static_cast<Command>(static_cast<int>(c.kind()));
  if (kind == Command::kStart && !takeoff_) {
    spdlog::info("command start from {} ({})", issuer, c.issuer());
    return start(now(), reply);  // answered when the mission starts, after a takeoff
  }
  if (c.kind() > msgs::mission::COMMAND_RETURN_HOME) {
    reply.reason("unknown command kind " + std::to_string(static_cast<int>(c.kind())));
  } else if (kind == Command::kStart) {
    reply.reason("start: taking off already");
  } else {
    const auto r = machine_.onCommand(now(), kind);
    reply.accepted(r.accepted);
    reply.reason(r.accepted ? "" : r.rejection);
    apply(r);
  }
  if (!reply.accepted())
    spdlog::warn("command {} from {} rejected: {}", c.kind() <= msgs::mission::COMMAND_RETURN_HOME ? toString(kind) : "?",
                 issuer, reply.reason());
  else
    spdlog::info("command {} from {} ({})", toString(kind), issuer, c.issuer());
  last_command_ = reply;
  status_due_ = true;  // the answer goes out with the next step, not from this callback
}

void SupervisorNode::onBeat(const msgs::health::Heartbeat& hb, const dds::fdds::SampleInfo& info) {
  // Under DDS-Security a heartbeat counts only from the service it names: swap_planner's
  // from the identity CN=planner, so no other participant can keep a dead service "alive"
  // or send a live one's SERVICE_STOPPING.
  if (hb.service() == service_.name()) return;  // our own beat
  if (service_.participant().secure()) {
    const auto identity = service_.participant().senderIdentity(info);
    if (!dds::identityOfService(identity, hb.service())) {
      forged_beats_.record(hb.service().substr(0, 64) + " from " + identity);  // names are the sender's: short
      return;
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (params_.vehicle_service == "auto" && vehicle_name_.empty() && !vehicle_writer_.empty() &&
      service_.participant().senderIdentity(info) == vehicle_writer_ && !watchedService(hb.service())) {
    vehicle_name_ = hb.service();  // services.vehicle auto: the service whose participant publishes the state
    spdlog::info("the vehicle is {}: it publishes swap/vehicle/state", vehicle_name_);
  }
  const auto service = watchedService(hb.service());
  if (!service) return;
  if (hb.state() != msgs::health::SERVICE_STOPPING) {
    machine_.services().beat(*service, wallSeconds());
  } else {
    spdlog::info("{} says it is stopping: its heartbeat is gone until it beats again", hb.service());
    machine_.services().stopping(*service);
  }
}

SupervisorNode::~SupervisorNode() {
  metrics_reader_.reset();
  health_reader_.reset();
  commands_reader_.reset();
  sightings_reader_.reset();
  meshes_reader_.reset();
  vehicle_reader_.reset();
  results_reader_.reset();
}

double SupervisorNode::now() const { return core::nsToSeconds(service_.clock().now()); }

std::optional<Service> SupervisorNode::watchedService(const std::string& name) const {
  if (name == params_.planner_service) return Service::kPlanner;
  if (name == params_.mapping_service) return Service::kMapping;
  if (name == (params_.vehicle_service == "auto" ? vehicle_name_ : params_.vehicle_service) && !name.empty())
    return Service::kVehicle;
  return std::nullopt;
}

const std::string& SupervisorNode::serviceName(Service service) const {
  switch (service) {
    case Service::kPlanner:
      return params_.planner_service;
    case Service::kMapping:
      return params_.mapping_service;
    default: {
      static const std::string unknown = "the vehicle (none publishes swap/vehicle/state yet)";
      if (params_.vehicle_service != "auto") return params_.vehicle_service;
      return vehicle_name_.empty() ? unknown : vehicle_name_;
    }
  }
}

void SupervisorNode::sendPath(uint64_t path_id, const std::vector<msgs::vehicle::Waypoint>& waypoints) {
  msgs::vehicle::PathCommand cmd;
  cmd.header().stamp_ns(service_.clock().now());
  cmd.header().frame_id("world");
  cmd.header().seq(++seq_);
  cmd.path_id(path_id);
  cmd.mode(msgs::vehicle::PATH_REPLACE);
  cmd.waypoints(waypoints);
  paths_->write(cmd);
}

void SupervisorNode::hold() {
  msgs::vehicle::PathCommand cmd;
  cmd.header().stamp_ns(service_.clock().now());
  cmd.header().frame_id("world");
  cmd.header().seq(++seq_);
  cmd.mode(msgs::vehicle::PATH_HOLD);
  paths_->write(cmd);
}

void SupervisorNode::apply(const StepResult& result) {
  for (const auto& a : result.actions) {
    switch (a.kind) {
      case Action::Kind::kRequestPlan: {
        if (!vehicle_) break;  // the machine times the request out and retries
        msgs::planner::PlanRequest req;
        req.header().stamp_ns(service_.clock().now());
        req.header().frame_id("world");
        req.header().seq(++seq_);
        req.request_id(a.plan.request_id);
        req.behaviour(behaviourMsg(a.plan.behaviour));
        req.semantic_id(a.plan.semantic);
        req.start(vehicle_->pose());
        req.time_budget(a.plan.planning_time_budget_s);
        req.mission_time_left(a.plan.mission_time_left_s);
        req.effort(static_cast<uint16_t>(std::min<uint32_t>(a.plan.effort, UINT16_MAX)));
        if (home_) req.home_position(*home_);
        requests_->write(req);
        break;
      }
      case Action::Kind::kSendPath: {
        const auto it = results_.find(a.path_id);
        if (it != results_.end()) {
          sendPath(a.path_id, it->second.path());
          results_.erase(it);
        }
        break;
      }
      case Action::Kind::kHold:
        spdlog::info("hold: {}", a.reason);
        hold();
        break;
      case Action::Kind::kRetraceHome:
        // Back along the flown trajectory: space the vehicle has been in is known free.
        sendPath(a.path_id, waypointsOf(path_.retraceHome()));
        break;
      case Action::Kind::kMissionDone:
      case Action::Kind::kMissionAborted:
        spdlog::info("mission {}: {}", a.kind == Action::Kind::kMissionDone ? "done" : "aborted", a.reason);
        finished_ = true;
        break;
    }
  }
}

void SupervisorNode::publishStatus() {
  const auto st = machine_.status();
  msgs::mission::MissionStatus msg;
  msg.header().stamp_ns(service_.clock().now());
  msg.header().frame_id("world");
  msg.header().seq(++seq_);
  msg.mode(modeMsg(st.mode));
  msg.active_semantic(st.active_semantic);
  msg.mission_time(st.mission_time_s);
  msg.time_budget(params_.mission.mission_time_budget_s);
  msg.behaviour_time_left(st.behaviour_time_left_s);
  msg.explored_volume(explored_);
  double inspected = 0, total = 0;
  for (const auto& [id, area] : semantic_area_) {
    inspected += area.first;
    total += area.second;
  }
  coverage_ = total > 0 ? inspected / total : 0.0;
  msg.semantic_coverage(coverage_);
  for (const auto& s : st.semantics) {
    msgs::mission::SemanticState ss;
    ss.semantic_id(s.id);
    ss.phase(phaseMsg(s.phase));
    ss.coverage(s.inspected_share);
    ss.holes(s.holes);
    ss.time_spent(s.hole_coverage_time_s + s.inspection_time_s);
    ss.unreachable_faces(s.unreachable_faces);
    ss.sweeps(s.sweeps);
    ss.tours(s.tours);
    ss.negative_gain_tours(s.negative_gain_tours);
    ss.note(s.last_reason);
    msg.semantics().push_back(ss);
  }
  for (const auto& mc : machine_.timeline()) {
    msgs::mission::ModeChange m;
    m.time_ns(core::secondsToNs(std::max(0.0, mc.time_s)));
    m.mode(modeMsg(mc.mode));
    m.semantic_id(mc.semantic);
    m.reason(mc.reason);
    msg.timeline().push_back(m);
  }
  msg.flown_path(waypointsOf(path_.flown()));
  msg.history(history_);
  msg.distance_flown(vehicle_ ? vehicle_->distance_flown() : 0.0);
  msg.planner_compute_time(compute_total_);
  msg.compute_time_by_behaviour(compute_by_behaviour_);
  msg.detail(st.detail);
  msg.end_reason(st.end_reason);
  msg.last_command(last_command_);
  status_->write(msg);
  service_.setStatus(std::string(toString(st.mode)) + ": " + st.detail);
}

void SupervisorNode::resumeSavedMission(double now_s) {
  if (params_.state_dir.empty()) return;
  const auto path = checkpointPath(params_.state_dir);
  std::optional<SupervisorCheckpoint> saved;
  try {
    std::filesystem::create_directories(params_.state_dir);
    saved = loadCheckpoint(path);
    if (!saved) return;
    const Mode behaviour = saved->mission.mission.behaviour;
    if (behaviour == Mode::kIdle || behaviour == Mode::kDone || behaviour == Mode::kAborted) {
      // A mission that ended (or never began) is over: the next start begins a new one.
      spdlog::info("state {}: the previous mission is {}; not resumed", path, toString(behaviour));
      return;
    }
    machine_.restore(now_s, saved->mission);
  } catch (const std::exception& e) {
    // Kept aside for a post-mortem; the supervisor starts as if new.
    std::error_code ec;
    std::filesystem::rename(path, path + ".rejected", ec);
    spdlog::error("state {} not resumed ({}); kept as {}.rejected", path, e.what(), path);
    return;
  }
  const auto& cp = *saved;
  auto poses = [](const std::vector<SupervisorCheckpoint::Pose>& saved) {
    std::vector<FlownPose> out;
    for (const auto& p : saved) out.push_back({p.x, p.y, p.z, p.yaw, 0.0});
    return out;
  };
  path_.assign(poses(cp.flown), poses(cp.retrace));
  for (const auto& h : cp.history) {
    msgs::mission::ProgressSample s;
    s.mission_time(h.mission_time_s);
    s.semantic_coverage(h.semantic_coverage);
    s.explored_volume(h.explored_volume_m3);
    history_.push_back(s);
  }
  compute_total_ = cp.compute_total_s;
  compute_by_behaviour_.assign(cp.compute_by_behaviour_s.begin(), cp.compute_by_behaviour_s.end());
  semantic_area_ = cp.semantic_area;
  msgs::common::Vec3 h;
  h.x(cp.mission.mission.home.x);
  h.y(cp.mission.mission.home.y);
  h.z(cp.mission.mission.home.z);
  home_ = h;
  started_ = true;
  hold();  // the old instance's path is not ours to trust; the machine asks for a new one
  spdlog::info(
      "resumed mission from {}: {} at {:.1f} s of mission time, {} semantics; holding until the services are seen",
      path, toString(cp.mission.mission.behaviour), now_s - cp.mission.mission.start_time_s,
      cp.mission.mission.semantics.size());
}

void SupervisorNode::saveMission() {
  SupervisorCheckpoint cp;
  cp.mission = machine_.checkpoint();
  auto pose = [](const FlownPose& p) { return SupervisorCheckpoint::Pose{p.x, p.y, p.z, p.yaw}; };
  for (const auto& p : path_.flown()) cp.flown.push_back(pose(p));
  for (const auto& p : path_.loopFree()) cp.retrace.push_back(pose(p));
  for (const auto& s : history_) cp.history.push_back({s.mission_time(), s.semantic_coverage(), s.explored_volume()});
  cp.compute_total_s = compute_total_;
  for (size_t i = 0; i < cp.compute_by_behaviour_s.size() && i < compute_by_behaviour_.size(); ++i)
    cp.compute_by_behaviour_s[i] = compute_by_behaviour_[i];
  cp.semantic_area = semantic_area_;
  try {
    saveCheckpoint(checkpointPath(params_.state_dir), cp);
    if (save_failing_) spdlog::info("mission state saved again");
    save_failing_ = false;
    service_.setDegraded(false);
  } catch (const std::exception& e) {
    // The previous state file stays; the mission goes on, reported degraded until a save succeeds.
    if (!save_failing_) spdlog::error("cannot save the mission state: {}", e.what());
    save_failing_ = true;
    service_.setDegraded(true);
  }
}

void SupervisorNode::step() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (status_due_) {  // a command's answer
    publishStatus();
    status_due_ = false;
  }
  if (!service_.clock().valid()) return;  // waiting for the simulated clock
  const double t = now();
  if (!resume_checked_) {
    resume_checked_ = true;
    resumeSavedMission(t);
  }
  // Heartbeats: a service is alive while it beats within the timeout (the machine's table).
  const auto wall = std::chrono::steady_clock::now();
  const auto changes = machine_.services().refresh(wallSeconds(), params_.heartbeat_timeout_s);
  for (const auto& change : changes) {
    const auto& name = serviceName(change.service);
    if (change.first)
      spdlog::info("{} heartbeat seen", name);
    else
      spdlog::warn("{} heartbeat {}", name, change.liveness == Liveness::kAlive ? "back" : "lost");
  }
  apply(machine_.refreshServices(t, changes));
  std::string missing;  // what keeps an automatic start waiting
  const auto alive = machine_.services().alive();
  for (std::size_t i = 0; i < kServiceCount; ++i)
    if (!alive[i]) missing += (missing.empty() ? "no heartbeat from " : ", ") + serviceName(static_cast<Service>(i));
  if (params_.auto_start && !started_) autoStart(t, missing);
  if (takeoff_ && t - takeoff_->started_s > params_.takeoff_timeout_s)
    failTakeoff("the vehicle did not take off within " + std::to_string(static_cast<int>(params_.takeoff_timeout_s)) +
                " s");
  // Results whose compute time has been hovered out.
  while (!deferred_.empty() && deferred_.front().due_s <= t) {
    const auto r = deferred_.front().result;
    deferred_.pop_front();
    if (r.status() == msgs::planner::PLAN_FOUND) results_[r.request_id()] = r;
    home_estimate_.planned(t, r.time_to_home(), r.status() == msgs::planner::PLAN_FOUND ? r.cost() : 0.0);
    PlanResult pr{r.request_id(), statusOf(r.status()), r.cost(), r.compute_time(), r.residual_faces(), r.reason()};
    if (r.status() != msgs::planner::PLAN_FOUND && !r.reason().empty())
      spdlog::info("plan {} ({}): {}", r.request_id(), toString(pr.status), r.reason());
    apply(machine_.onPlanResult(t, pr));
  }
  // The retrace route home bounds how long returning home can take without a planner.
  if (path_.loopFree().size() > 1 && wall - last_home_estimate_ > kHomeEstimatePeriod) {
    apply(machine_.onTimeToHomeEstimate(
        t, home_estimate_.estimate(t, path_.retraceLength(), params_.mission.homing_speed_mps)));
    last_home_estimate_ = wall;
  }
  apply(machine_.tick(t));
  if (started_ && (history_.empty() || t - history_.back().mission_time() >= params_.history_period_s)) {
    msgs::mission::ProgressSample s;
    s.mission_time(machine_.status().mission_time_s);
    s.semantic_coverage(coverage_);
    s.explored_volume(explored_);
    history_.push_back(s);
  }
  bool save_now = false;
  if (machine_.mode() != last_mode_) {
    last_mode_ = machine_.mode();
    const auto& timeline = machine_.timeline();
    spdlog::info("mode {}{}", toString(last_mode_), timeline.empty() ? "" : ": " + timeline.back().reason);
    save_now = true;
  }
  if (!params_.state_dir.empty() && started_ &&
      (save_now || wall - last_save_ >= std::chrono::duration<double>(params_.checkpoint_period_s))) {
    saveMission();
    last_save_ = wall;
  }
  if (wall - last_status_ >= std::chrono::duration<double>(params_.status_period_s) || finished_) {
    publishStatus();
    last_status_ = wall;
  }
  if (finished_ && params_.exit_when_done) {
    status_->waitForAcknowledgments(std::chrono::milliseconds(2000));
    service_.requestStop(0);
  }
}

}  // namespace swap::supervisor
