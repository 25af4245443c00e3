#include "sim/px4_link.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

#include "core/params.hpp"

namespace swap::sim {
namespace {

int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

px4::LossAction lossAction(const std::string& name) {
  for (int a = 0; a <= 7; ++a)
    if (px4::lossActionName(static_cast<px4::LossAction>(a)) == name) return static_cast<px4::LossAction>(a);
  return px4::LossAction::kPosition;
}

template <class Message>
void drain(std::mutex& m, std::vector<Message>& inbox, std::vector<Message>& out) {
  std::lock_guard<std::mutex> lock(m);
  out.swap(inbox);
  inbox.clear();
}

}  // namespace

Px4LinkParams Px4LinkParams::fromConfig(const core::Config& c) {
  Px4LinkParams p;
  auto& a = p.autopilot;
  a.release = px4::parseRelease(c.getChoice("px4.release", px4::releaseNames()));
  p.domain = static_cast<int>(c.getInt("px4.domain_id", {-1, 232}));
  p.ns = c.getString("px4.namespace");
  p.status_rate_hz = c.getDouble("px4.status_rate_hz", {0.5, 100});
  p.lockstep_lead_s = c.getDouble("px4.lockstep_lead_s", {0.02, 10});
  p.lockstep_wall_s = c.getDouble("px4.lockstep_wall_s", {0.05, 10});
  a.system_id = static_cast<uint8_t>(c.getInt("px4.system_id", {1, 255}));
  a.component_id = static_cast<uint8_t>(c.getInt("px4.component_id", {1, 255}));
  a.offboard_loss_timeout_s = c.getDouble("px4.COM_OF_LOSS_T");
  a.offboard_loss_action = lossAction(c.getChoice("px4.COM_OBL_RC_ACT", {"position", "altitude", "return", "land", "hold"}));
  a.disarm_landed_s = c.getDouble("px4.COM_DISARM_LAND");
  a.disarm_preflight_s = c.getDouble("px4.COM_DISARM_PRFLT");
  const auto gimbal = c.getDoubles("vehicle.gimbal_pitch_range_deg", 2);
  a.gimbal_min_pitch_deg = gimbal[0];
  a.gimbal_max_pitch_deg = gimbal[1];
  a.gimbal_rate_dps = c.getDouble("vehicle.gimbal_rate_dps");
  auto& f = a.faults;
  f.deny_arming = c.getBool("px4.faults.deny_arming", false);
  f.takeover_at_s = c.getDouble("px4.faults.takeover_at_s", -1.0);
  f.odometry_nan_at_s = c.getDouble("px4.faults.odometry_nan_at_s", -1.0);
  f.odometry_stop_at_s = c.getDouble("px4.faults.odometry_stop_at_s", -1.0);
  f.odometry_fault_s = c.getDouble("px4.faults.odometry_fault_s", 2.0);
  f.ekf_reset_at_s = c.getDouble("px4.faults.ekf_reset_at_s", -1.0);
  if (c.has("px4.faults.ekf_reset_shift_m")) {
    const auto s = c.getDoubles("px4.faults.ekf_reset_shift_m", 3, {-1000, 1000});
    f.ekf_reset_shift = {s[0], s[1], s[2]};
  }
  f.ekf_reset_yaw_deg = c.getDouble("px4.faults.ekf_reset_yaw_deg", 20.0, {-180, 180});
  core::validateConfig(c, [&] { a.validate(); }, "px4.");
  return p;
}

Px4Link::Px4Link(const Px4LinkParams& params, int swap_domain, const core::Vec3& home, double yaw,
                 Autopilot::GroundFn ground)
    : params_(params),
      interface_(px4::Interface::of(params.autopilot.release, params.ns)),
      autopilot_(params.autopilot, home, yaw, std::move(ground)) {
  dds::ParticipantOptions options;
  options.name = "px4_micro_xrce_dds";  // the Agent's participant name
  options.domain = params_.domain >= 0 ? params_.domain : swap_domain;
  options.allow_security = false;
  participant_ = std::make_unique<dds::Participant>(options);
  auto& dp = *participant_;
  using namespace ::px4::common;
  odometry_ = std::make_unique<dds::Writer<VehicleOdometry_PubSubType>>(
      dp, px4::fromPx4<VehicleOdometry_PubSubType>(interface_.odometry));
  acks_ = std::make_unique<dds::Writer<VehicleCommandAck_PubSubType>>(
      dp, px4::fromPx4<VehicleCommandAck_PubSubType>(interface_.command_ack));
  formats_ = std::make_unique<dds::Writer<MessageFormatResponse_PubSubType>>(
      dp, px4::fromPx4<MessageFormatResponse_PubSubType>(interface_.format_response));
  if (interface_.release == px4::Release::kV1_15)
    status_v1_15_ = std::make_unique<dds::Writer<::px4::v1_15::VehicleStatus_PubSubType>>(
        dp, px4::fromPx4<::px4::v1_15::VehicleStatus_PubSubType>(interface_.status));
  else
    status_v1_16_ = std::make_unique<dds::Writer<::px4::v1_16::VehicleStatus_PubSubType>>(
        dp, px4::fromPx4<::px4::v1_16::VehicleStatus_PubSubType>(interface_.status));
  modes_reader_ = std::make_unique<dds::Reader<OffboardControlMode_PubSubType>>(
      dp, px4::toPx4<OffboardControlMode_PubSubType>(interface_.offboard_mode),
      [this](const OffboardControlMode_& m, const dds::fdds::SampleInfo&) {
        last_stream_wall_ns_ = steadyNs();
        last_stream_sim_ = now_sim_.load();  // simulated time stands still until the next step
        std::lock_guard<std::mutex> lock(mutex_);
        modes_in_.push_back(m);
      });
  setpoints_reader_ = std::make_unique<dds::Reader<TrajectorySetpoint_PubSubType>>(
      dp, px4::toPx4<TrajectorySetpoint_PubSubType>(interface_.setpoint),
      [this](const TrajectorySetpoint_& m, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        setpoints_in_.push_back(m);
        setpoint_arrivals_ns_.push_back(steadyNs());
      });
  commands_reader_ = std::make_unique<dds::Reader<VehicleCommand_PubSubType>>(
      dp, px4::toPx4<VehicleCommand_PubSubType>(interface_.command),
      [this](const VehicleCommand_& m, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        commands_in_.push_back(m);
      });
  formats_reader_ = std::make_unique<dds::Reader<MessageFormatRequest_PubSubType>>(
      dp, px4::toPx4<MessageFormatRequest_PubSubType>(interface_.format_request),
      [this](const MessageFormatRequest_& m, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        formats_in_.push_back(m);
      });
  spdlog::info("PX4 {} emulation on domain {}: {} ... (COM_OF_LOSS_T {:.1f} s, COM_OBL_RC_ACT {})",
               px4::releaseName(interface_.release), participant_->domain(), interface_.status.name,
               params_.autopilot.offboard_loss_timeout_s, px4::lossActionName(params_.autopilot.offboard_loss_action));
}

Px4Link::~Px4Link() {
  // Readers first: their callbacks fill the inboxes.
  formats_reader_.reset();
  commands_reader_.reset();
  setpoints_reader_.reset();
  modes_reader_.reset();
}

bool Px4Link::mayAdvanceTo(double t) const {
  const double last = last_stream_sim_.load();
  if (last < 0 || t - last <= params_.lockstep_lead_s) return true;
  // A companion whose participant is gone (lease expired, or left) is not waited for at all.
  if (modes_reader_->matchedWriters() == 0) return true;
  return steadyNs() - last_stream_wall_ns_.load() >= static_cast<int64_t>(params_.lockstep_wall_s * 1e9);
}

void Px4Link::step(double dt, double t) {
  std::vector<::px4::common::OffboardControlMode_> modes;
  std::vector<::px4::common::TrajectorySetpoint_> setpoints;
  std::vector<::px4::common::VehicleCommand_> commands;
  std::vector<::px4::common::MessageFormatRequest_> formats;
  drain(mutex_, modes_in_, modes);
  drain(mutex_, setpoints_in_, setpoints);
  drain(mutex_, commands_in_, commands);
  drain(mutex_, formats_in_, formats);
  const double now = t - dt;  // what arrived since the last step is applied at its start
  for (const auto& m : modes) autopilot_.offboardMode(m, now);
  for (const auto& s : setpoints) autopilot_.setpoint(s, now);
  for (const auto& c : commands)
    if (auto ack = autopilot_.command(c, now)) acks_->write(*ack);
  for (const auto& f : formats) formats_->write(autopilot_.formatResponse(f, now));
  autopilot_.step(dt, t);
  if (auto o = autopilot_.odometry(t)) odometry_->write(*o);
  publishStatus(t);
  now_sim_ = t;
  const auto& events = autopilot_.events();
  for (; events_logged_ < events.size(); ++events_logged_)
    spdlog::info("PX4 t={:.2f} s: {}", events[events_logged_].t, events[events_logged_].what);
}

SetpointTiming Px4Link::setpointTiming() const {
  std::vector<double> ms;
  SetpointTiming r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 1; i < setpoint_arrivals_ns_.size(); ++i) {
      const double gap_ms = 1e-6 * static_cast<double>(setpoint_arrivals_ns_[i] - setpoint_arrivals_ns_[i - 1]);
      if (gap_ms > 1e3 * params_.lockstep_wall_s)
        ++r.gaps;
      else
        ms.push_back(gap_ms);
    }
  }
  if (ms.empty()) return r;
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size())))]; };
  r.intervals = ms.size();
  r.p50_ms = at(0.5);
  r.p99_ms = at(0.99);
  r.max_ms = ms.back();
  return r;
}

void Px4Link::publishStatus(double t) {
  const auto s = autopilot_.status(t);
  const bool changed = s.nav_state != last_status_.nav_state || s.arming_state != last_status_.arming_state ||
                       s.failsafe != last_status_.failsafe;
  if (!changed && t < next_status_) return;
  next_status_ = t + 1.0 / params_.status_rate_hz;
  last_status_ = s;
  if (status_v1_15_) status_v1_15_->write(px4::statusMessage<::px4::v1_15::VehicleStatus_>(s));
  if (status_v1_16_) status_v1_16_->write(px4::statusMessage<::px4::v1_16::VehicleStatus_>(s));
}

}  // namespace swap::sim
