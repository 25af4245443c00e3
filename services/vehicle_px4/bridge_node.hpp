#pragma once
// The DDS node of swap_vehicle_px4: swap's vehicle on a real (or emulated) PX4. On swap's side it
// is what swap_sim's vehicle is: it reads `swap/vehicle/command` and publishes
// `swap/vehicle/state` and `swap/sensor/camera` (the camera's pose from PX4's odometry and the
// commanded gimbal pitch); it also reads the mission's status (its end: land, return or hold) and
// the operators' commands (a resume gives control back). On PX4's side it speaks the pinned
// release's DDS interface (px4/px4_interface.hpp) on a participant of its own, without
// DDS-Security, as PX4's Micro XRCE-DDS Agent does: it checks the firmware's message formats,
// then streams OffboardControlMode and TrajectorySetpoint at `stream_rate_hz` while swap has
// control, and sends VehicleCommands with their acks. OffboardController decides; this node
// converts (frames: local_frame.hpp) and carries.

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/config.hpp"
#include "dds/endpoints.hpp"
#include "dds/service.hpp"
#include "px4/px4_interface.hpp"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"
#include "vehicle_px4/format_check.hpp"
#include "vehicle_px4/local_frame.hpp"
#include "vehicle_px4/offboard_controller.hpp"

namespace swap::px4 {

/// The inspection camera as the bridge reports it (CameraView): the simulator's `camera` keys.
struct CameraSpec {
  double horizontal_fov_deg = 120, vertical_fov_deg = 90;
  int width_px = 2592, height_px = 1496;
  double max_range_m = 7.0;
  double rate_hz = 5.0;
  double gimbal_min_pitch_deg = -90, gimbal_max_pitch_deg = 30, gimbal_rate_dps = 120;
  void validate() const;
};

struct BridgeParams {
  Release release = Release::kV1_16;  ///< px4_release
  int px4_domain = -1;                ///< -1: swap's
  std::string px4_namespace;
  bool check_formats = true;
  Addressing addressing;
  ControllerParams controller;
  double stream_rate_hz = 20.0;
  double state_rate_hz = 20.0;
  CameraSpec camera;

  static BridgeParams fromConfig(const core::Config& config);
};

class BridgeNode : public dds::Node {
 public:
  BridgeNode(dds::Service& service, const core::Config& config);
  ~BridgeNode() override;
  void step() override;
  std::chrono::milliseconds period() const override { return std::chrono::milliseconds(2); }

 private:
  void onOdometry(const ::px4::common::VehicleOdometry_& o);
  void onPath(const msgs::vehicle::PathCommand& c);
  void onMissionStatus(const msgs::mission::MissionStatus& s);
  void stream(double now_s);
  void sendSetpoint(const Setpoint& sp);
  void sendGimbal(double pitch);
  void publishState(double now_s);
  void publishCamera(double now_s);
  void checkFormats(double now_s);
  double now() const;

  dds::Service& service_;
  BridgeParams params_;
  Interface interface_;
  std::unique_ptr<dds::Participant> px4_participant_;
  std::mutex mutex_;  // guards everything below (DDS callbacks and the main loop)
  OffboardController controller_;
  LocalFrame frame_;
  FormatCheck formats_;
  std::optional<WorldPose> pose_;
  double camera_pitch_ = 0;  // the gimbal's estimated pitch, slewing towards the commanded one
  double last_camera_update_s_ = -1;
  double distance_flown_ = 0;
  uint32_t resets_seen_ = 0;
  std::optional<msgs::mission::MissionMode> mission_mode_;
  std::size_t timeline_seen_ = 0;  // mode changes of the mission status already looked at
  double next_stream_s_ = 0, next_state_s_ = 0, next_frame_s_ = 0, last_stream_s_ = -1;
  uint64_t state_seq_ = 0, frame_seq_ = 0;
  uint64_t setpoints_sent_ = 0;
  std::string logged_problem_;

  std::unique_ptr<dds::Writer<::px4::common::OffboardControlMode_PubSubType>> modes_;
  std::unique_ptr<dds::Writer<::px4::common::TrajectorySetpoint_PubSubType>> setpoints_;
  std::unique_ptr<dds::Writer<::px4::common::VehicleCommand_PubSubType>> commands_;
  std::unique_ptr<dds::Writer<::px4::common::MessageFormatRequest_PubSubType>> format_requests_;
  std::unique_ptr<dds::Reader<::px4::common::VehicleOdometry_PubSubType>> odometry_reader_;
  std::unique_ptr<dds::Reader<::px4::common::VehicleCommandAck_PubSubType>> acks_reader_;
  std::unique_ptr<dds::Reader<::px4::common::MessageFormatResponse_PubSubType>> formats_reader_;
  std::unique_ptr<dds::Reader<::px4::v1_15::VehicleStatus_PubSubType>> status_v1_15_reader_;
  std::unique_ptr<dds::Reader<::px4::v1_16::VehicleStatus_PubSubType>> status_v1_16_reader_;

  std::unique_ptr<dds::Writer<msgs::vehicle::VehicleStatePubSubType>> state_;
  std::unique_ptr<dds::Writer<msgs::sensor::CameraViewPubSubType>> camera_;
  std::unique_ptr<dds::Reader<msgs::vehicle::PathCommandPubSubType>> paths_reader_;
  std::unique_ptr<dds::Reader<msgs::mission::MissionStatusPubSubType>> mission_reader_;
  std::unique_ptr<dds::Reader<msgs::mission::MissionCommandPubSubType>> operator_reader_;
};

}  // namespace swap::px4
