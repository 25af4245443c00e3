#pragma once
// swap_sim's PX4 emulation on the wire (`swap_sim --vehicle px4`): an emulated Autopilot behind
// the pinned release's topics, type names and QoS, on a participant of its own without
// DDS-Security (PX4's Agent has none), as the Micro XRCE-DDS Agent presents a real PX4. Messages
// are applied at the simulator's step; odometry goes out every step, the status at its rate and
// on every change, an ack for every command PX4 answers.
//
// Lockstep (as PX4's SITL with its simulator): while a companion streams OffboardControlMode,
// simulated time does not run more than `lockstep_lead_s` past the last one, so a slow companion
// on a loaded machine is not mistaken for a lost one. A stream silent for `lockstep_wall_s` of
// wall time is gone (a killed bridge, or one that handed control back): time runs on, and
// COM_OF_LOSS_T takes its course; a companion whose DDS participant is gone is not waited for.
// The window is long (2 s) because a companion starved of CPU for half a second is common on a
// loaded 2-core machine, and time that runs on under a stale setpoint with velocity feed-forward
// carries the vehicle up to v / MPC_XY_P past it.

#include <chrono>
#include <memory>
#include <mutex>
#include <vector>

#include "core/config.hpp"
#include "dds/endpoints.hpp"
#include "px4/px4_interface.hpp"
#include "sim/px4_autopilot.hpp"

namespace swap::sim {

struct Px4LinkParams {
  int domain = -1;                 ///< PX4's DDS domain (UXRCE_DDS_DOM_ID); -1: swap's
  std::string ns;                  ///< the Agent's namespace, "" for none
  double status_rate_hz = 5.0;     ///< vehicle_status (and on every change)
  double lockstep_lead_s = 0.1;    ///< [s sim] ahead of the last OffboardControlMode at most
  double lockstep_wall_s = 2.0;    ///< [s wall] a stream this silent is gone
  AutopilotParams autopilot;

  /// From swap_sim's `px4` section; core::ConfigError naming the key.
  static Px4LinkParams fromConfig(const core::Config& config);
};

/// How regularly the companion's setpoints arrived, in wall time: intervals between consecutive
/// TrajectorySetpoints, silences longer than `lockstep_wall_s` (no stream) counted apart.
struct SetpointTiming {
  std::size_t intervals = 0, gaps = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

class Px4Link {
 public:
  Px4Link(const Px4LinkParams& params, int swap_domain, const core::Vec3& home, double yaw, Autopilot::GroundFn ground);
  ~Px4Link();

  /// Applies the messages that arrived, advances the autopilot by dt to t and publishes.
  void step(double dt, double t);
  /// Simulated time may advance to `t`: no companion streams, or its last OffboardControlMode
  /// is recent enough.
  bool mayAdvanceTo(double t) const;
  const Autopilot& autopilot() const { return autopilot_; }
  const px4::Interface& interface() const { return interface_; }
  SetpointTiming setpointTiming() const;

 private:
  void publishStatus(double t);

  Px4LinkParams params_;
  px4::Interface interface_;
  Autopilot autopilot_;
  std::unique_ptr<dds::Participant> participant_;
  mutable std::mutex mutex_;  // guards the inboxes and arrival times (filled on DDS threads)
  std::vector<::px4::common::OffboardControlMode_> modes_in_;
  std::vector<::px4::common::TrajectorySetpoint_> setpoints_in_;
  std::vector<int64_t> setpoint_arrivals_ns_;  // steady clock
  std::vector<::px4::common::VehicleCommand_> commands_in_;
  std::vector<::px4::common::MessageFormatRequest_> formats_in_;
  std::atomic<int64_t> last_stream_wall_ns_{0};
  std::atomic<double> now_sim_{0};               // the simulator's time after the last step
  std::atomic<double> last_stream_sim_{-1};      // its value when the last OffboardControlMode arrived
  double next_status_ = 0;
  std::size_t events_logged_ = 0;
  px4::Status last_status_;

  std::unique_ptr<dds::Writer<::px4::common::VehicleOdometry_PubSubType>> odometry_;
  std::unique_ptr<dds::Writer<::px4::common::VehicleCommandAck_PubSubType>> acks_;
  std::unique_ptr<dds::Writer<::px4::common::MessageFormatResponse_PubSubType>> formats_;
  std::unique_ptr<dds::Writer<::px4::v1_15::VehicleStatus_PubSubType>> status_v1_15_;
  std::unique_ptr<dds::Writer<::px4::v1_16::VehicleStatus_PubSubType>> status_v1_16_;
  std::unique_ptr<dds::Reader<::px4::common::OffboardControlMode_PubSubType>> modes_reader_;
  std::unique_ptr<dds::Reader<::px4::common::TrajectorySetpoint_PubSubType>> setpoints_reader_;
  std::unique_ptr<dds::Reader<::px4::common::VehicleCommand_PubSubType>> commands_reader_;
  std::unique_ptr<dds::Reader<::px4::common::MessageFormatRequest_PubSubType>> formats_reader_;
};

}  // namespace swap::sim
