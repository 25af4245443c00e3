#include "px4/px4_interface.hpp"

#include <stdexcept>

#include "px4_msgs/format_hash.hpp"

namespace swap::px4 {
namespace {

// `name` e.g. "fmu/out/vehicle_status", `version` the message's MESSAGE_VERSION in the release.
template <class Message>
InterfaceTopic topic(const std::string& ns, const std::string& name, const std::string& type, unsigned version) {
  InterfaceTopic t;
  t.name = "rt/" + (ns.empty() ? "" : ns + "/") + name + (version ? "_v" + std::to_string(version) : "");
  t.format_name = name;
  t.type_name = "px4_msgs::msg::dds_::" + type + "_";
  t.format_hash = FormatHash<Message>::value;
  return t;
}

}  // namespace

const std::vector<std::string>& releaseNames() {
  static const std::vector<std::string> names{"v1.15", "v1.16"};
  return names;
}

Release parseRelease(const std::string& name) {
  if (name == "v1.15") return Release::kV1_15;
  if (name == "v1.16") return Release::kV1_16;
  throw std::invalid_argument("PX4 release '" + name + "' is not supported (v1.15, v1.16)");
}

std::string releaseName(Release release) { return release == Release::kV1_15 ? "v1.15" : "v1.16"; }

Interface Interface::of(Release release, const std::string& ns) {
  using namespace ::px4::common;
  Interface i;
  i.release = release;
  // Message versions of the release (px4_msgs MESSAGE_VERSION): v1.15 has none; v1.16 puts
  // VehicleStatus at 1 and every other message swap uses at 0.
  i.odometry = topic<VehicleOdometry_>(ns, "fmu/out/vehicle_odometry", "VehicleOdometry", 0);
  if (release == Release::kV1_15)
    i.status = topic<::px4::v1_15::VehicleStatus_>(ns, "fmu/out/vehicle_status", "VehicleStatus", 0);
  else
    i.status = topic<::px4::v1_16::VehicleStatus_>(ns, "fmu/out/vehicle_status", "VehicleStatus", 1);
  i.command_ack = topic<VehicleCommandAck_>(ns, "fmu/out/vehicle_command_ack", "VehicleCommandAck", 0);
  i.format_response = topic<MessageFormatResponse_>(ns, "fmu/out/message_format_response", "MessageFormatResponse", 0);
  i.offboard_mode = topic<OffboardControlMode_>(ns, "fmu/in/offboard_control_mode", "OffboardControlMode", 0);
  i.setpoint = topic<TrajectorySetpoint_>(ns, "fmu/in/trajectory_setpoint", "TrajectorySetpoint", 0);
  i.command = topic<VehicleCommand_>(ns, "fmu/in/vehicle_command", "VehicleCommand", 0);
  i.format_request = topic<MessageFormatRequest_>(ns, "fmu/in/message_format_request", "MessageFormatRequest", 0);
  return i;
}

std::vector<const InterfaceTopic*> Interface::checkedTopics() const {
  return {&odometry, &status, &command_ack, &offboard_mode, &setpoint, &command};
}

}  // namespace swap::px4
