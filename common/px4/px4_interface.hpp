#pragma once
// PX4's DDS interface as its Micro XRCE-DDS Agent presents it, for one pinned release: the wire
// names of the topics swap uses ("rt/" [+ namespace "/"] + "fmu/in|out/<name>", + "_v<N>" when
// the message's version is not 0), the type names PX4 fixes (px4_msgs::msg::dds_::<Name>_), the
// QoS class (px4_in / px4_out in config/dds/swap_profiles.xml) and the format hash the firmware
// answers for each. swap_vehicle_px4 speaks it as the companion computer, swap_sim's emulation
// as the autopilot. Layouts: idl/px4/.

#include <cstdint>
#include <string>
#include <vector>

#include "dds/topics.hpp"
#include "px4_msgs/px4_commonPubSubTypes.h"
#include "px4_msgs/px4_v1_15PubSubTypes.h"
#include "px4_msgs/px4_v1_16PubSubTypes.h"
#include "px4_msgs/px4_wire_check.hpp"

namespace swap::px4 {

enum class Release { kV1_15, kV1_16 };
/// "v1.15" or "v1.16"; std::invalid_argument naming the supported ones otherwise.
Release parseRelease(const std::string& name);
std::string releaseName(Release release);
/// The names parseRelease accepts.
const std::vector<std::string>& releaseNames();

/// One PX4 topic on the wire.
struct InterfaceTopic {
  std::string name;         ///< DDS topic, e.g. rt/fmu/out/vehicle_status_v1
  std::string format_name;  ///< as the format check names it, e.g. fmu/out/vehicle_status
  std::string type_name;    ///< e.g. px4_msgs::msg::dds_::VehicleStatus_
  uint32_t format_hash = 0; ///< of the release's layout (idl/px4/, swap_idl.py px4-hashes)
};

struct Interface {
  Release release = Release::kV1_16;
  // PX4 -> companion (PX4's writers: px4_out)
  InterfaceTopic odometry, status, command_ack, format_response;
  // companion -> PX4 (PX4's readers: px4_in)
  InterfaceTopic offboard_mode, setpoint, command, format_request;

  /// `ns`: the Agent's namespace (`uxrce_dds_client start -n NS`), "" for none.
  static Interface of(Release release, const std::string& ns = "");
  /// The topics whose layout must match the firmware's (all but the format exchange itself).
  std::vector<const InterfaceTopic*> checkedTopics() const;
};

/// A swap endpoint spec for a PX4 topic, PX4 -> companion or companion -> PX4.
template <class PubSubType>
dds::Topic<PubSubType> fromPx4(const InterfaceTopic& t) {
  return {t.name, "px4_out", t.type_name};
}
template <class PubSubType>
dds::Topic<PubSubType> toPx4(const InterfaceTopic& t) {
  return {t.name, "px4_in", t.type_name};
}

/// Calls f(VehicleStatus PubSubType{}) for the release's VehicleStatus layout.
template <class F>
decltype(auto) withStatusType(Release release, F&& f) {
  if (release == Release::kV1_15) return f(::px4::v1_15::VehicleStatus_PubSubType{});
  return f(::px4::v1_16::VehicleStatus_PubSubType{});
}

}  // namespace swap::px4
