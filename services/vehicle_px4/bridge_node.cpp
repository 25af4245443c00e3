#include "vehicle_px4/bridge_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "core/params.hpp"
#include "core/world_bounds.hpp"

namespace swap::px4 {
namespace {

using SampleInfo = dds::fdds::SampleInfo;

core::Vec3 vec3(const core::Config& c, const std::string& key) {
  const auto v = c.getDoubles(key, 3, {-1e5, 1e5});
  return {v[0], v[1], v[2]};
}

msgs::common::Pose poseMsg(const core::Vec3& p, const core::Quat& q) {
  msgs::common::Pose m;
  m.position().x(p.x());
  m.position().y(p.y());
  m.position().z(p.z());
  m.orientation().w(q.w());
  m.orientation().x(q.x());
  m.orientation().y(q.y());
  m.orientation().z(q.z());
  return m;
}

msgs::vehicle::PathStatus pathStatus(PathReport r) {
  switch (r) {
    case PathReport::kActive: return msgs::vehicle::PATH_ACTIVE;
    case PathReport::kArrived: return msgs::vehicle::PATH_ARRIVED;
    case PathReport::kRejected: return msgs::vehicle::PATH_REJECTED;
    case PathReport::kHolding: return msgs::vehicle::PATH_HOLDING;
    case PathReport::kSuspended: return msgs::vehicle::PATH_SUSPENDED;
    default: return msgs::vehicle::PATH_IDLE;
  }
}

bool terminal(msgs::mission::MissionMode m) {
  return m == msgs::mission::MODE_DONE || m == msgs::mission::MODE_ABORTED;
}

}  // namespace

void CameraSpec::validate() const {
  core::ParamCheck()
      .range("horizontal_fov_deg", horizontal_fov_deg, {1, 179})
      .range("vertical_fov_deg", vertical_fov_deg, {1, 179})
      .range("image_width_px", width_px, {1, 100000})
      .range("image_height_px", height_px, {1, 100000})
      .range("max_range_m", max_range_m, {0.1, 1000})
      .range("rate_hz", rate_hz, {0.1, 100})
      .range("gimbal_pitch_range_deg", gimbal_min_pitch_deg, {-90, 0})
      .range("gimbal_pitch_range_deg", gimbal_max_pitch_deg, {0, 90})
      .range("gimbal_rate_dps", gimbal_rate_dps, {1, 1000})
      .done();
}

BridgeParams BridgeParams::fromConfig(const core::Config& c) {
  BridgeParams p;
  try {
    p.release = parseRelease(c.getChoice("px4_release", releaseNames()));
  } catch (const std::invalid_argument& e) {
    c.fail("px4_release", e.what());
  }
  p.px4_domain = static_cast<int>(c.getInt("px4.domain_id", {-1, 232}));
  p.px4_namespace = c.getString("px4.namespace");
  p.check_formats = c.getBool("px4.check_formats");
  p.addressing.target_system = static_cast<uint8_t>(c.getInt("px4.target_system", {0, 255}));
  p.addressing.target_component = static_cast<uint8_t>(c.getInt("px4.target_component", {0, 255}));
  p.addressing.source_system = static_cast<uint8_t>(c.getInt("px4.source_system", {1, 255}));
  p.addressing.source_component = static_cast<uint16_t>(c.getInt("px4.source_component", {1, 999}));
  p.stream_rate_hz = c.getDouble("stream_rate_hz", {2, 100});
  p.state_rate_hz = c.getDouble("state_rate_hz", {1, 200});
  auto& k = p.controller;
  k.pre_stream_s = c.getDouble("pre_stream_s");
  k.engage_timeout_s = c.getDouble("engage_timeout_s");
  k.odometry_timeout_s = c.getDouble("odometry_timeout_s");
  k.status_timeout_s = c.getDouble("status_timeout_s");
  const auto end = c.getChoice("on_mission_end", {"land", "return", "hold"});
  k.on_mission_end = end == "land" ? MissionEnd::kLand : end == "return" ? MissionEnd::kReturn : MissionEnd::kHold;
  k.commands.ack_timeout_s = c.getDouble("commands.ack_timeout_s");
  k.commands.attempts = c.getWhole("commands.attempts");
  k.commands.in_progress_s = c.getDouble("commands.in_progress_s");
  auto& f = k.follower;
  f.speed_mps = c.getDouble("follower.speed_mps");
  f.max_speed_mps = c.getDouble("follower.max_speed_mps");
  f.acceleration_mps2 = c.getDouble("follower.acceleration_mps2");
  f.yaw_rate_dps = c.getDouble("follower.yaw_rate_dps");
  f.acceptance_radius_m = c.getDouble("follower.acceptance_radius_m");
  f.yaw_tolerance_deg = c.getDouble("follower.yaw_tolerance_deg");
  f.max_lead_m = c.getDouble("follower.max_lead_m");
  auto& s = k.safety;
  s.max_speed_mps = c.getDouble("safety.max_speed_mps");
  s.margin_m = c.getDouble("geofence.margin_m");
  s.bounds = {vec3(c, "geofence.min"), vec3(c, "geofence.max")};
  if (const auto world = c.getString("geofence.bounds_world", ""); !world.empty())
    s.bounds = core::worldFileBounds(world);  // a simulated world's: min and max do not apply
  auto& cam = p.camera;
  cam.horizontal_fov_deg = c.getDouble("camera.horizontal_fov_deg");
  cam.vertical_fov_deg = c.getDouble("camera.vertical_fov_deg");
  cam.width_px = c.getWhole("camera.image_width_px");
  cam.height_px = c.getWhole("camera.image_height_px");
  cam.max_range_m = c.getDouble("camera.max_range_m");
  cam.rate_hz = c.getDouble("camera.rate_hz");
  const auto gimbal = c.getDoubles("camera.gimbal_pitch_range_deg", 2);
  cam.gimbal_min_pitch_deg = gimbal[0];
  cam.gimbal_max_pitch_deg = gimbal[1];
  cam.gimbal_rate_dps = c.getDouble("camera.gimbal_rate_dps");
  core::validateConfig(c, [&] { cam.validate(); }, "camera.");
  core::validateConfig(c, [&] { f.validate(); }, "follower.");
  core::validateConfig(c, [&] { k.commands.validate(); }, "commands.");
  core::validateConfig(c, [&] { k.validate(); });  // its safety's keys are full ones
  return p;
}

BridgeNode::BridgeNode(dds::Service& service, const core::Config& config)
    : service_(service),
      params_(BridgeParams::fromConfig(config)),
      interface_(Interface::of(params_.release, params_.px4_namespace)),
      controller_(params_.controller, params_.addressing),
      formats_(interface_) {
  using namespace ::px4::common;
  dds::ParticipantOptions options;
  options.name = "swap_vehicle_px4.px4";
  options.domain = params_.px4_domain >= 0 ? params_.px4_domain : service.participant().domain();
  options.allow_security = false;  // PX4's Agent speaks plain DDS
  px4_participant_ = std::make_unique<dds::Participant>(options);
  auto& px = *px4_participant_;
  modes_ = std::make_unique<dds::Writer<OffboardControlMode_PubSubType>>(px, toPx4<OffboardControlMode_PubSubType>(interface_.offboard_mode));
  setpoints_ = std::make_unique<dds::Writer<TrajectorySetpoint_PubSubType>>(px, toPx4<TrajectorySetpoint_PubSubType>(interface_.setpoint));
  commands_ = std::make_unique<dds::Writer<VehicleCommand_PubSubType>>(px, toPx4<VehicleCommand_PubSubType>(interface_.command));
  format_requests_ = std::make_unique<dds::Writer<MessageFormatRequest_PubSubType>>(
      px, toPx4<MessageFormatRequest_PubSubType>(interface_.format_request));
  formats_reader_ = std::make_unique<dds::Reader<MessageFormatResponse_PubSubType>>(
      px, fromPx4<MessageFormatResponse_PubSubType>(interface_.format_response),
      [this](const MessageFormatResponse_& r, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        const bool checking = formats_.state() == FormatCheck::State::kChecking;
        formats_.onResponse(r);
        if (checking && formats_.state() == FormatCheck::State::kPassed)
          spdlog::info("PX4's message formats match px4_release {} ({} topics)", releaseName(params_.release),
                       formats_.checked());
      });
  // Until the formats are known to match, nothing of PX4's is decoded into decisions.
  odometry_reader_ = std::make_unique<dds::Reader<VehicleOdometry_PubSubType>>(
      px, fromPx4<VehicleOdometry_PubSubType>(interface_.odometry),
      [this](const VehicleOdometry_& o, const SampleInfo&) { onOdometry(o); });
  acks_reader_ = std::make_unique<dds::Reader<VehicleCommandAck_PubSubType>>(
      px, fromPx4<VehicleCommandAck_PubSubType>(interface_.command_ack), [this](const VehicleCommandAck_& a, const SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (formats_.state() == FormatCheck::State::kPassed || !params_.check_formats) controller_.onAck(a, now());
      });
  const auto on_status = [this](const Status& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (formats_.state() == FormatCheck::State::kPassed || !params_.check_formats) controller_.onStatus(s, now());
  };
  if (params_.release == Release::kV1_15)
    status_v1_15_reader_ = std::make_unique<dds::Reader<::px4::v1_15::VehicleStatus_PubSubType>>(
        px, fromPx4<::px4::v1_15::VehicleStatus_PubSubType>(interface_.status),
        [on_status](const ::px4::v1_15::VehicleStatus_& m, const SampleInfo&) { on_status(statusOf(m)); });
  else
    status_v1_16_reader_ = std::make_unique<dds::Reader<::px4::v1_16::VehicleStatus_PubSubType>>(
        px, fromPx4<::px4::v1_16::VehicleStatus_PubSubType>(interface_.status),
        [on_status](const ::px4::v1_16::VehicleStatus_& m, const SampleInfo&) { on_status(statusOf(m)); });

  auto& dp = service.participant();
  state_ = std::make_unique<dds::Writer<msgs::vehicle::VehicleStatePubSubType>>(dp, dds::topics::kVehicleState);
  camera_ = std::make_unique<dds::Writer<msgs::sensor::CameraViewPubSubType>>(dp, dds::topics::kCamera);
  paths_reader_ = std::make_unique<dds::Reader<msgs::vehicle::PathCommandPubSubType>>(
      dp, dds::topics::kVehicleCommand, [this](const msgs::vehicle::PathCommand& c, const SampleInfo&) { onPath(c); });
  mission_reader_ = std::make_unique<dds::Reader<msgs::mission::MissionStatusPubSubType>>(
      dp, dds::topics::kMissionStatus,
      [this](const msgs::mission::MissionStatus& s, const SampleInfo&) { onMissionStatus(s); });
  // Who may send these is DDS-Security's business (operator identities only).
  operator_reader_ = std::make_unique<dds::Reader<msgs::mission::MissionCommandPubSubType>>(
      dp, dds::topics::kMissionCommand, [this](const msgs::mission::MissionCommand& c, const SampleInfo&) {
        if (c.kind() != msgs::mission::COMMAND_START && c.kind() != msgs::mission::COMMAND_RESUME) return;
        std::lock_guard<std::mutex> lock(mutex_);
        controller_.onOperatorResume(now());
      });
  spdlog::info("PX4 {} on domain {}: {} ... {}; geofence [{:.1f} {:.1f} {:.1f}]..[{:.1f} {:.1f} {:.1f}] + {:.1f} m, "
               "speed limit {:.1f} m/s, setpoints at {:.0f} Hz",
               releaseName(params_.release), px4_participant_->domain(), interface_.odometry.name,
               interface_.setpoint.name, params_.controller.safety.bounds.min.x(), params_.controller.safety.bounds.min.y(),
               params_.controller.safety.bounds.min.z(), params_.controller.safety.bounds.max.x(),
               params_.controller.safety.bounds.max.y(), params_.controller.safety.bounds.max.z(),
               params_.controller.safety.margin_m, params_.controller.safety.max_speed_mps, params_.stream_rate_hz);
}

BridgeNode::~BridgeNode() {
  operator_reader_.reset();
  mission_reader_.reset();
  paths_reader_.reset();
  status_v1_16_reader_.reset();
  status_v1_15_reader_.reset();
  acks_reader_.reset();
  odometry_reader_.reset();
  formats_reader_.reset();
}

double BridgeNode::now() const { return core::nsToSeconds(service_.clock().now()); }

void BridgeNode::onOdometry(const ::px4::common::VehicleOdometry_& o) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (params_.check_formats && formats_.state() != FormatCheck::State::kPassed) return;
  const double t = now();
  std::string why;
  const auto pose = frame_.toWorld(o, t, why);
  if (!pose) {
    controller_.onBadOdometry(why, t);
    return;
  }
  if (frame_.resets() != resets_seen_) {
    resets_seen_ = frame_.resets();
    spdlog::warn("PX4 reset its estimate (reset_counter {}): swap's frame follows it without a jump", o.reset_counter());
  }
  if (pose_) distance_flown_ += (pose->position - pose_->position).norm();
  pose_ = pose;
  controller_.onOdometry(pose->position, pose->yaw, pose->velocity, t);
}

void BridgeNode::onPath(const msgs::vehicle::PathCommand& c) {
  PathRequest r;
  r.path_id = c.path_id();
  r.hold = c.mode() == msgs::vehicle::PATH_HOLD;
  r.max_speed = c.max_speed();
  for (const auto& w : c.waypoints())
    r.waypoints.push_back({{w.x(), w.y(), w.z()}, w.yaw(), w.camera_pitch()});
  std::lock_guard<std::mutex> lock(mutex_);
  controller_.onPath(r, now());
}

void BridgeNode::onMissionStatus(const msgs::mission::MissionStatus& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Only an end seen happening counts: the latched status of a mission that ended before this
  // bridge started (or restarted) must not land the vehicle.
  if (mission_mode_ && !terminal(*mission_mode_) && terminal(s.mode()))
    controller_.onMissionEnd(s.mode() == msgs::mission::MODE_DONE, now());
  // An operator's start or resume the supervisor acted on, seen in its timeline: the command
  // itself (MissionCommand, volatile) is missed when it was written before this reader matched
  // the sender's writer. Only what is new since the first status counts: a restarted bridge does
  // not take control on an old resume.
  const auto& timeline = s.timeline();
  if (mission_mode_ && timeline.size() > timeline_seen_) {
    for (std::size_t i = timeline_seen_; i < timeline.size(); ++i)
      if (timeline[i].reason().rfind("resume command", 0) == 0 || timeline[i].reason().rfind("start command", 0) == 0)
        controller_.onOperatorResume(now());
  }
  timeline_seen_ = timeline.size();
  mission_mode_ = s.mode();
}

void BridgeNode::checkFormats(double now_s) {
  if (!params_.check_formats || formats_.state() == FormatCheck::State::kPassed) return;
  if (formats_.state() == FormatCheck::State::kFailed) {
    spdlog::error("refusing to fly: {}", formats_.error());
    service_.setStatus("refused: " + formats_.error());
    service_.requestStop(dds::kExitConfig);
    return;
  }
  if (auto request = formats_.due(now_s)) {
    format_requests_->write(*request);
    if (formats_.unanswered() > 0 && formats_.unanswered() % 10 == 0)
      spdlog::warn("PX4 does not answer the message format check ({} requests): is the Agent running, on domain {}?",
                   formats_.unanswered(), px4_participant_->domain());
  }
}

void BridgeNode::sendSetpoint(const Setpoint& sp) {
  // NED in PX4's current local frame; timestamp 0: PX4 stamps it on receipt.
  ::px4::common::TrajectorySetpoint_ m;
  m.timestamp(0);
  const core::Vec3 p = frame_.positionToNed(sp.position), v = frame_.velocityToNed(sp.velocity),
                   a = frame_.velocityToNed(sp.acceleration);
  m.position({float(p.x()), float(p.y()), float(p.z())});
  m.velocity({float(v.x()), float(v.y()), float(v.z())});
  m.acceleration({float(a.x()), float(a.y()), float(a.z())});
  m.jerk({NAN, NAN, NAN});
  m.yaw(static_cast<float>(frame_.yawToNed(sp.yaw)));
  m.yawspeed(NAN);
  setpoints_->write(m);
  ++setpoints_sent_;
}

void BridgeNode::sendGimbal(double pitch) {
  // MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW: pitch and yaw in degrees (yaw 0: ahead), rates NaN.
  ::px4::common::VehicleCommand_ c;
  const auto& a = params_.addressing;
  c.command(kCmdGimbalPitchYaw);
  c.param1(static_cast<float>(core::radToDeg(pitch)));
  c.param2(0.0f);
  c.param3(NAN);
  c.param4(NAN);
  c.target_system(a.target_system);
  c.target_component(a.target_component);
  c.source_system(a.source_system);
  c.source_component(a.source_component);
  c.from_external(true);
  commands_->write(c);
}

void BridgeNode::stream(double now_s) {
  const Output out = controller_.tick(now_s);
  if (out.offboard_mode) {
    ::px4::common::OffboardControlMode_ m;
    m.timestamp(0);
    m.position(true);
    m.velocity(true);
    m.acceleration(true);
    modes_->write(m);
  }
  if (out.setpoint) sendSetpoint(*out.setpoint);
  if (out.command) commands_->write(*out.command);
  if (out.gimbal_pitch) sendGimbal(*out.gimbal_pitch);
}

void BridgeNode::publishState(double now_s) {
  if (!pose_) return;
  // The gimbal's pitch: slewing to the commanded one at its rate (PX4 does not report it here).
  const auto& cam = params_.camera;
  const double target = std::clamp(controller_.report().camera_pitch, core::degToRad(cam.gimbal_min_pitch_deg),
                                   core::degToRad(cam.gimbal_max_pitch_deg));
  if (last_camera_update_s_ >= 0) {
    const double step = core::degToRad(cam.gimbal_rate_dps) * std::max(0.0, now_s - last_camera_update_s_);
    camera_pitch_ += std::clamp(target - camera_pitch_, -step, step);
  }
  last_camera_update_s_ = now_s;
  const auto& r = controller_.report();
  msgs::vehicle::VehicleState m;
  m.header().stamp_ns(core::secondsToNs(now_s));
  m.header().frame_id("world");
  m.header().seq(++state_seq_);
  m.pose(poseMsg(pose_->position, pose_->orientation));
  m.velocity().x(pose_->velocity.x());
  m.velocity().y(pose_->velocity.y());
  m.velocity().z(pose_->velocity.z());
  m.yaw(pose_->yaw);
  m.path_id(r.path_id);
  m.path_status(pathStatus(r.status));
  m.waypoint_index(r.waypoint);
  m.path_progress(std::clamp(r.progress, 0.0, 1.0));
  m.distance_flown(distance_flown_);
  m.collisions(0);  // a real vehicle does not know; the simulator counts them
  m.camera_pitch(camera_pitch_);
  m.landed(r.landed);
  m.note(r.note);
  state_->write(m);
}

void BridgeNode::publishCamera(double now_s) {
  if (!pose_ || !controller_.odometryValid(now_s)) return;
  const auto& cam = params_.camera;
  // The optical frame: the body's, pitched by the gimbal (> 0 looks up).
  const core::Quat q = pose_->orientation * core::Quat(Eigen::AngleAxisd(-camera_pitch_, core::Vec3::UnitY()));
  msgs::sensor::CameraView v;
  v.header().stamp_ns(core::secondsToNs(now_s));
  v.header().frame_id("world");
  v.header().seq(++frame_seq_);
  v.pose(poseMsg(pose_->position, q));
  v.hfov(core::degToRad(cam.horizontal_fov_deg));
  v.vfov(core::degToRad(cam.vertical_fov_deg));
  v.width_px(static_cast<uint32_t>(cam.width_px));
  v.height_px(static_cast<uint32_t>(cam.height_px));
  v.max_range(cam.max_range_m);
  v.min_pitch(core::degToRad(cam.gimbal_min_pitch_deg));
  v.max_pitch(core::degToRad(cam.gimbal_max_pitch_deg));
  camera_->write(v);
}

void BridgeNode::step() {
  std::lock_guard<std::mutex> lock(mutex_);
  const double t = now();
  checkFormats(t);
  if (t >= next_stream_s_) {
    stream(t);
    // Keep the rate's phase; after a stall (a paused clock, a busy machine) start afresh.
    next_stream_s_ = t - next_stream_s_ < 1.0 / params_.stream_rate_hz ? next_stream_s_ + 1.0 / params_.stream_rate_hz
                                                                      : t + 1.0 / params_.stream_rate_hz;
  }
  if (t >= next_state_s_) {
    publishState(t);
    next_state_s_ = t + 1.0 / params_.state_rate_hz;
  }
  if (t >= next_frame_s_) {
    publishCamera(t);
    next_frame_s_ = t + 1.0 / params_.camera.rate_hz;
  }
  const auto& r = controller_.report();
  char status[200];
  std::snprintf(status, sizeof(status), "%s, path %llu%s%s", phaseName(controller_.phase()),
                static_cast<unsigned long long>(r.path_id), r.note.empty() ? "" : ": ", r.note.c_str());
  service_.setStatus(status);
  service_.setDegraded(controller_.phase() == Phase::kSuspended || controller_.phase() == Phase::kWaiting);
}

}  // namespace swap::px4
