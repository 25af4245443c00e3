#include "vehicle_px4/command_sender.hpp"

#include <gtest/gtest.h>

namespace swap::px4 {
namespace {

::px4::common::VehicleCommandAck_ ack(uint32_t command, uint8_t result, uint8_t to_system = 1, uint16_t to_component = 191) {
  ::px4::common::VehicleCommandAck_ a;
  a.command(command);
  a.result(result);
  a.target_system(to_system);
  a.target_component(to_component);
  return a;
}

CommandRequest arm() {
  CommandRequest r;
  r.command = kCmdArmDisarm;
  r.param1 = 1;
  r.label = "arm";
  return r;
}

TEST(CommandSender, SendsAddressedAndFinishesOnAccept) {
  CommandSender s(CommandParams{}, Addressing{});
  s.start(arm(), 0);
  const auto c = s.due(0);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->command(), kCmdArmDisarm);
  EXPECT_EQ(c->target_system(), 1);
  EXPECT_EQ(c->source_component(), 191);
  EXPECT_TRUE(c->from_external());
  EXPECT_FALSE(s.due(0.1));  // waits for the ack
  s.onAck(ack(kCmdArmDisarm, kAccepted), 0.1);
  const auto out = s.takeOutcome();
  ASSERT_TRUE(out);
  EXPECT_TRUE(out->accepted);
  EXPECT_FALSE(s.busy());
}

TEST(CommandSender, RetriesWithoutAnAckThenNamesTheFailure) {
  CommandParams p;
  p.ack_timeout_s = 0.5;
  p.attempts = 3;
  CommandSender s(p, Addressing{});
  s.start(arm(), 0);
  int sends = 0;
  for (double t = 0; t < 3.0; t += 0.05)
    if (s.due(t)) ++sends;
  EXPECT_EQ(sends, 3);
  const auto out = s.takeOutcome();
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->accepted);
  EXPECT_NE(out->error.find("no answer from PX4 to ARM_DISARM (arm) after 3 attempts"), std::string::npos);
}

TEST(CommandSender, ADenialEndsItAtOnceWithPx4sAnswer) {
  CommandSender s(CommandParams{}, Addressing{});
  s.start(arm(), 0);
  ASSERT_TRUE(s.due(0));
  s.onAck(ack(kCmdArmDisarm, kDenied), 0.05);
  const auto out = s.takeOutcome();
  ASSERT_TRUE(out);
  EXPECT_EQ(out->error, "PX4 answered DENIED to ARM_DISARM (arm)");
}

TEST(CommandSender, AcksForOthersAreIgnored) {
  CommandSender s(CommandParams{}, Addressing{});
  s.start(arm(), 0);
  ASSERT_TRUE(s.due(0));
  s.onAck(ack(kCmdSetMode, kAccepted), 0.05);                // another command
  s.onAck(ack(kCmdArmDisarm, kAccepted, 1, 190), 0.05);      // another sender's
  EXPECT_FALSE(s.takeOutcome());
  EXPECT_TRUE(s.busy());
}

TEST(CommandSender, TemporaryRejectionsAreRetriedAndReported) {
  CommandParams p;
  p.attempts = 2;
  CommandSender s(p, Addressing{});
  s.start(arm(), 0);
  ASSERT_TRUE(s.due(0));
  s.onAck(ack(kCmdArmDisarm, kTemporarilyRejected), 0.05);
  ASSERT_TRUE(s.due(0.6));
  s.onAck(ack(kCmdArmDisarm, kTemporarilyRejected), 0.65);
  EXPECT_FALSE(s.due(1.2));
  const auto out = s.takeOutcome();
  ASSERT_TRUE(out);
  EXPECT_NE(out->error.find("TEMPORARILY_REJECTED"), std::string::npos);
}

}  // namespace
}  // namespace swap::px4
