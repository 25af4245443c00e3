#include "px4/px4_interface.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace swap::px4 {
namespace {

TEST(Px4Interface, WireNamesFollowTheAgentsRules) {
  const auto v16 = Interface::of(Release::kV1_16);
  EXPECT_EQ(v16.status.name, "rt/fmu/out/vehicle_status_v1");  // MESSAGE_VERSION 1 in v1.16
  EXPECT_EQ(v16.odometry.name, "rt/fmu/out/vehicle_odometry");
  EXPECT_EQ(v16.setpoint.name, "rt/fmu/in/trajectory_setpoint");
  EXPECT_EQ(v16.setpoint.type_name, "px4_msgs::msg::dds_::TrajectorySetpoint_");
  EXPECT_EQ(v16.status.format_name, "fmu/out/vehicle_status");
  const auto v15 = Interface::of(Release::kV1_15, "uav_1");
  EXPECT_EQ(v15.status.name, "rt/uav_1/fmu/out/vehicle_status");  // no versions before v1.16
  EXPECT_EQ(v15.command.name, "rt/uav_1/fmu/in/vehicle_command");
}

TEST(Px4Interface, FormatHashesAreThoseOfThePinnedMessages) {
  // FNV-1a of the .msg field lines of px4_msgs v1.15.4 / v1.16.0 (the firmware's own numbers).
  EXPECT_EQ(Interface::of(Release::kV1_15).status.format_hash, 0xa492864eu);
  EXPECT_EQ(Interface::of(Release::kV1_16).status.format_hash, 0xf779fa65u);
  EXPECT_EQ(Interface::of(Release::kV1_16).odometry.format_hash, 0x3af07476u);
  EXPECT_EQ(Interface::of(Release::kV1_16).setpoint.format_hash, 0xf614acdeu);
  EXPECT_EQ(Interface::of(Release::kV1_16).command.format_hash, 0xcba514afu);
}

TEST(Px4Interface, ReleasesParseAndUnknownOnesAreNamed) {
  EXPECT_EQ(parseRelease("v1.15"), Release::kV1_15);
  EXPECT_EQ(releaseName(parseRelease("v1.16")), "v1.16");
  try {
    parseRelease("1.14");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v1.15, v1.16"), std::string::npos);
  }
}

}  // namespace
}  // namespace swap::px4
