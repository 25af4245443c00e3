#include "vehicle_px4/format_check.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace swap::px4 {
namespace {

::px4::common::MessageFormatResponse_ answer(const ::px4::common::MessageFormatRequest_& r, uint32_t hash) {
  ::px4::common::MessageFormatResponse_ a;
  a.protocol_version(1);
  a.topic_name(r.topic_name());
  a.success(true);
  a.message_hash(hash);
  return a;
}

std::string nameOf(const ::px4::common::MessageFormatRequest_& r) { return r.topic_name().data(); }

TEST(FormatCheck, PassesWhenEveryTopicMatches) {
  const auto i = Interface::of(Release::kV1_16);
  FormatCheck check(i);
  double t = 0;
  while (check.state() == FormatCheck::State::kChecking && t < 10) {
    if (auto r = check.due(t)) {
      for (const auto* topic : i.checkedTopics())
        if (topic->format_name == nameOf(*r)) check.onResponse(answer(*r, topic->format_hash));
    }
    t += 0.1;
  }
  EXPECT_EQ(check.state(), FormatCheck::State::kPassed);
}

TEST(FormatCheck, AFirmwareOfAnotherReleaseIsRefusedNamingTheTopic) {
  // A v1.15 bridge against v1.16 firmware: VehicleStatus differs.
  const auto mine = Interface::of(Release::kV1_15), firmware = Interface::of(Release::kV1_16);
  FormatCheck check(mine);
  for (double t = 0; check.state() == FormatCheck::State::kChecking && t < 10; t += 0.1)
    if (auto r = check.due(t))
      for (const auto* topic : firmware.checkedTopics())
        if (topic->format_name == nameOf(*r)) check.onResponse(answer(*r, topic->format_hash));
  ASSERT_EQ(check.state(), FormatCheck::State::kFailed);
  EXPECT_NE(check.error().find("fmu/out/vehicle_status differs from px4_release v1.15"), std::string::npos)
      << check.error();
}

TEST(FormatCheck, KeepsAskingASilentPx4) {
  FormatCheck check(Interface::of(Release::kV1_16), 1.0);
  int sent = 0;
  for (int i = 0; i <= 100; ++i)
    if (check.due(i * 0.05)) ++sent;
  EXPECT_EQ(sent, 6);  // t = 0, 1, ..., 5
  EXPECT_EQ(check.unanswered(), 5);
  EXPECT_EQ(check.state(), FormatCheck::State::kChecking);
}

TEST(FormatCheck, AnswersToOtherTopicsAreIgnored) {
  FormatCheck check(Interface::of(Release::kV1_16));
  auto r = check.due(0);
  ASSERT_TRUE(r);
  std::array<char, 50> other{};
  std::strcpy(other.data(), "fmu/out/sensor_combined");
  auto a = answer(*r, 1);
  a.topic_name(other);
  check.onResponse(a);
  EXPECT_EQ(check.state(), FormatCheck::State::kChecking);
  EXPECT_EQ(check.checked(), 0u);
}

}  // namespace
}  // namespace swap::px4
