#include "vehicle_px4/offboard_controller.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

#include "core/params.hpp"

namespace swap::px4 {
namespace {

CommandRequest setMode(uint8_t main, uint8_t sub, const char* label) {
  CommandRequest r;
  r.command = kCmdSetMode;
  r.param1 = 1;  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED: p2/p3 are PX4's own modes
  r.param2 = main;
  r.param3 = sub;
  r.label = label;
  return r;
}

CommandRequest armCommand() {
  CommandRequest r;
  r.command = kCmdArmDisarm;
  r.param1 = 1;
  r.label = "arm";
  return r;
}

std::string text(const core::Vec3& p) {
  char s[64];
  std::snprintf(s, sizeof(s), "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return s;
}

}  // namespace

const char* phaseName(Phase phase) {
  switch (phase) {
    case Phase::kWaiting: return "waiting for PX4";
    case Phase::kIdle: return "idle";
    case Phase::kEngaging: return "taking control";
    case Phase::kFlying: return "flying";
    case Phase::kSuspended: return "suspended";
    case Phase::kHandedOver: return "handed over";
  }
  return "?";
}

void ControllerParams::validate() const {
  follower.validate();
  safety.validate();
  commands.validate();
  core::ParamCheck()
      .range("pre_stream_s", pre_stream_s, {0.1, 10})
      .range("engage_timeout_s", engage_timeout_s, {1, 120})
      .rule("engage_timeout_s", engage_timeout_s > pre_stream_s, "must exceed pre_stream_s")
      .range("odometry_timeout_s", odometry_timeout_s, {0.02, 10})
      .range("status_timeout_s", status_timeout_s, {0.2, 60})
      .rule("max_speed_mps", follower.max_speed_mps <= safety.max_speed_mps,
            "the follower's max_speed_mps must not exceed the safety limit")
      .done();
}

OffboardController::OffboardController(ControllerParams params, Addressing addressing)
    : params_((params.validate(), params)),
      follower_(params_.follower),
      safety_(params_.safety),
      sender_(params_.commands, addressing) {
  report_.note = "waiting for PX4's status and odometry";
}

void OffboardController::enterPhase(Phase phase, const std::string& note) {
  if (phase != phase_) spdlog::info("{} -> {}{}{}", phaseName(phase_), phaseName(phase), note.empty() ? "" : ": ", note);
  phase_ = phase;
  report_.note = note;
}

bool OffboardController::odometryValid(double now_s) const {
  return odometry_s_ >= 0 && now_s - odometry_s_ <= params_.odometry_timeout_s;
}

void OffboardController::onStatus(const Status& s, double now_s) {
  status_ = s;
  status_s_ = now_s;
  report_.landed = !s.armed();
  switch (phase_) {
    case Phase::kWaiting:
      if (odometry_s_ < 0) break;
      if (s.armed())  // a restarted bridge: PX4 flies on without it, and swap does not barge in
        suspend("PX4 is armed in " + navStateName(s.nav_state) + ": swap takes control after an operator's resume");
      else
        enterPhase(Phase::kIdle, "");
      break;
    case Phase::kFlying:
      if (!s.armed())
        suspend("PX4 disarmed the vehicle");
      else if (s.nav_state != kNavOffboard && !handing_over_)
        suspend(leftOffboardReason());
      break;
    case Phase::kSuspended:
    case Phase::kHandedOver:
      if (!s.armed()) enterPhase(Phase::kIdle, phase_ == Phase::kHandedOver ? "landed and disarmed" : "PX4 disarmed");
      break;
    default: break;
  }
}

std::string OffboardController::leftOffboardReason() const {
  const std::string mode = navStateName(status_->nav_state);
  if (status_->user_intention != kNavOffboard) return "a pilot took over (PX4 in " + mode + ")";
  if (status_->failsafe) return "PX4 failsafe (" + mode + ")";
  return "PX4 left offboard (" + mode + ")";
}

void OffboardController::onOdometry(const core::Vec3& position, double yaw, const core::Vec3& velocity, double now_s) {
  position_ = position;
  yaw_ = yaw;
  velocity_ = velocity;
  odometry_s_ = now_s;
  odometry_problem_.clear();
  if (phase_ == Phase::kWaiting && status_) onStatus(*status_, status_s_);
}

void OffboardController::onBadOdometry(const std::string& why, double) { odometry_problem_ = why; }

void OffboardController::onAck(const ::px4::common::VehicleCommandAck_& ack, double now_s) { sender_.onAck(ack, now_s); }

void OffboardController::onOperatorResume(double) {
  if (phase_ == Phase::kSuspended || phase_ == Phase::kHandedOver) authorized_ = true;
}

void OffboardController::onPath(const PathRequest& path, double now_s) {
  if (!path.hold) {
    std::string why = path.path_id == 0 ? "path id 0" : path.waypoints.empty() ? "no waypoints" : "";
    for (std::size_t i = 0; i < path.waypoints.size() && why.empty(); ++i)
      if (!safety_.inside(path.waypoints[i].position))
        why = "waypoint " + std::to_string(i) + " " + text(path.waypoints[i].position) + " outside the geofence";
    if (!why.empty()) {
      spdlog::warn("path {} rejected: {}", path.path_id, why);
      report_ = {PathReport::kRejected, path.path_id, 0, 0, report_.camera_pitch, report_.landed, why};
      if (!path.waypoints.empty() && !safety_.inside(path.waypoints.back().position)) ++violations_;
      return;
    }
  }
  switch (phase_) {
    case Phase::kWaiting:
      if (!path.hold)
        report_ = {PathReport::kRejected, path.path_id, 0, 0, 0, true, "PX4 is not connected (no status or odometry)"};
      break;
    case Phase::kIdle:
      if (!path.hold) engage(path, now_s);
      break;
    case Phase::kEngaging: pending_ = path; break;
    case Phase::kFlying: follow(path); break;
    case Phase::kSuspended:
    case Phase::kHandedOver:
      if (path.hold) break;
      if (!authorized_) {
        spdlog::warn("path {} ignored: {} (an operator's resume gives control back)", path.path_id, report_.note);
        break;
      }
      authorized_ = false;
      engage(path, now_s);
      break;
  }
}

void OffboardController::engage(const PathRequest& path, double now_s) {
  pending_ = path;
  engage_start_s_ = now_s;
  mode_asked_ = arm_asked_ = false;
  climb_first_ = !status_ || !status_->armed();
  safety_.restart();
  enterPhase(Phase::kEngaging, "streaming setpoints before asking PX4 for offboard");
  report_.status = PathReport::kActive;
  report_.path_id = path.path_id;
  report_.progress = 0;
  report_.waypoint = 0;
}

void OffboardController::fail(const std::string& why) {
  spdlog::error("taking control failed: {}", why);
  const uint64_t id = pending_ ? pending_->path_id : report_.path_id;
  pending_.reset();
  if (status_ && status_->armed())
    suspend(why);
  else
    enterPhase(Phase::kIdle, why);
  report_.status = PathReport::kRejected;
  report_.path_id = id;
  report_.note = why;
}

void OffboardController::suspend(const std::string& why) {
  spdlog::warn("suspended: {}; no more setpoints until an operator resumes", why);
  enterPhase(Phase::kSuspended, why);
  report_.status = PathReport::kSuspended;
  pending_.reset();
  handing_over_ = false;
  authorized_ = false;
  sender_ = CommandSender(params_.commands, sender_.addressing());  // nothing more is sent
  follower_.hold(position_, yaw_);
}

void OffboardController::onMissionEnd(bool done, double now_s) {
  const MissionEnd how = done ? params_.on_mission_end : MissionEnd::kHold;
  if (phase_ == Phase::kEngaging) fail("the mission ended");
  if (phase_ == Phase::kFlying && !handing_over_) handOver(how, now_s);
}

void OffboardController::handOver(MissionEnd how, double now_s) {
  handing_over_ = true;
  follower_.hold(position_, yaw_);
  if (how == MissionEnd::kLand)
    sender_.start(setMode(kMainAuto, kAutoLand, "land"), now_s);
  else if (how == MissionEnd::kReturn)
    sender_.start(setMode(kMainAuto, kAutoReturn, "return"), now_s);
  else
    sender_.start(setMode(kMainAuto, kAutoLoiter, "hold"), now_s);
}

void OffboardController::follow(const PathRequest& path) {
  rejected_by_limits_ = false;
  holding_for_odometry_ = false;
  safety_.restart();  // the follower starts again from the vehicle, not from its last setpoint
  // The report is the new path's from now on: never the last one's arrival under the new id.
  report_.path_id = path.path_id;
  report_.status = path.hold ? PathReport::kHolding : PathReport::kActive;
  report_.progress = 0;
  report_.waypoint = 0;
  if (path.hold) {
    follower_.hold(position_, yaw_);
    return;
  }
  auto waypoints = path.waypoints;
  waypoint_offset_ = 1;
  if (climb_first_) {  // a takeoff: straight up to the first waypoint's height, then the path
    FollowerWaypoint up{{position_.x(), position_.y(), waypoints.front().position.z()}, yaw_,
                        waypoints.front().camera_pitch};
    waypoints.insert(waypoints.begin(), up);
    waypoint_offset_ = 2;
    climb_first_ = false;
  }
  follower_.follow(path.path_id, waypoints, path.max_speed, position_, yaw_);
}

Setpoint OffboardController::limited(const Setpoint& sp, double dt_s) {
  std::string why = safety_.check(sp.position, sp.velocity, dt_s);
  if (why.empty()) why = safety_.checkVehicle(position_);
  if (why.empty()) {
    safety_.sent(sp.position);
    return sp;
  }
  // Not sent: hold inside the fence, and the path is reported rejected for the planner to redo.
  ++violations_;
  spdlog::error("safety limit: {}; holding", why);
  rejected_by_limits_ = true;
  report_.note = why;
  follower_.hold(safety_.clamp(position_), yaw_);
  safety_.restart();
  Setpoint hold = follower_.step(dt_s, position_, yaw_);
  hold.camera_pitch = sp.camera_pitch;
  safety_.sent(hold.position);
  return hold;
}

void OffboardController::tickEngaging(double now_s, Output& out) {
  out.offboard_mode = true;
  out.setpoint = Setpoint{position_, core::Vec3::Zero(), core::Vec3::Zero(), yaw_, report_.camera_pitch};
  if (auto outcome = sender_.takeOutcome(); outcome && !outcome->accepted) return fail(outcome->error);
  if (!mode_asked_ && now_s - engage_start_s_ >= params_.pre_stream_s) {
    sender_.start(setMode(kMainOffboard, 0, "offboard mode"), now_s);
    mode_asked_ = true;
  }
  const bool offboard = status_ && status_->nav_state == kNavOffboard;
  if (mode_asked_ && offboard && !status_->armed() && !arm_asked_ && !sender_.busy()) {
    sender_.start(armCommand(), now_s);
    arm_asked_ = true;
  }
  if (offboard && status_->armed() && !sender_.busy()) {
    enterPhase(Phase::kFlying, "");
    auto path = *pending_;
    pending_.reset();
    follow(path);
    return;
  }
  if (now_s - engage_start_s_ > params_.engage_timeout_s)
    fail("PX4 did not enter offboard and arm within " + std::to_string(static_cast<int>(params_.engage_timeout_s)) +
         " s (it is in " + (status_ ? navStateName(status_->nav_state) : std::string("an unknown mode")) + ", " +
         (status_ && status_->armed() ? "armed" : "disarmed") + ")");
}

void OffboardController::tickFlying(double now_s, Output& out) {
  const double dt = last_tick_s_ >= 0 ? std::max(0.0, now_s - last_tick_s_) : 0.0;
  if (handing_over_) {
    if (auto outcome = sender_.takeOutcome()) {
      handing_over_ = outcome->accepted;
      if (outcome->accepted) {
        enterPhase(Phase::kHandedOver, "PX4 has it: " + outcome->request.label);
        report_.status = PathReport::kIdle;
        return;
      }
      spdlog::error("handing over failed: {}; holding in offboard", outcome->error);
      report_.note = outcome->error;
    }
  }
  const bool status_fresh = status_s_ >= 0 && now_s - status_s_ <= params_.status_timeout_s;
  if (!odometryValid(now_s) || !status_fresh) {
    if (!holding_for_odometry_) {
      holding_for_odometry_ = true;
      follower_.hold(position_, yaw_);  // where the vehicle last was for sure
      safety_.restart();
      report_.note = !status_fresh ? "no VehicleStatus from PX4" :
                     odometry_problem_.empty() ? "odometry stale" : odometry_problem_;
      spdlog::warn("holding: {}", report_.note);
    }
  } else if (holding_for_odometry_) {
    holding_for_odometry_ = false;
    spdlog::info("odometry back: the path goes on");
    report_.note.clear();
    follower_.resume(position_, yaw_);
    safety_.restart();
  }
  const Setpoint sp = limited(follower_.step(dt, position_, yaw_), dt);
  out.offboard_mode = true;
  out.setpoint = sp;
  report_.camera_pitch = sp.camera_pitch;
  report_.status = rejected_by_limits_    ? PathReport::kRejected
                   : follower_.arrived()  ? PathReport::kArrived
                   : follower_.holding()  ? PathReport::kHolding
                                          : PathReport::kActive;
  const auto next = static_cast<uint32_t>(follower_.nextWaypoint());
  report_.waypoint = next > waypoint_offset_ ? next - waypoint_offset_ : 0;
  report_.progress = follower_.progress();
  if (!gimbal_sent_ || std::abs(*gimbal_sent_ - sp.camera_pitch) > core::degToRad(0.5)) {
    out.gimbal_pitch = sp.camera_pitch;
    gimbal_sent_ = sp.camera_pitch;
  }
}

Output OffboardController::tick(double now_s) {
  Output out;
  if (phase_ == Phase::kEngaging) tickEngaging(now_s, out);
  if (phase_ == Phase::kFlying) tickFlying(now_s, out);
  if (phase_ != Phase::kEngaging && phase_ != Phase::kFlying) {
    out = Output{};  // never a setpoint or a stream outside control
    gimbal_sent_.reset();
  }
  out.command = sender_.due(now_s);
  last_tick_s_ = now_s;
  return out;
}

}  // namespace swap::px4
