// The checks every Reader applies on receipt (validation.hpp, the generated wire check, the
// safe type support), on the bytes of one real sample of every swap type and on mutations of
// them. The property that matters: a payload the wire check passes is one fastcdr decodes
// without throwing, so no malformed bytes can reach the decoder's exceptions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "dds/type_support.hpp"
#include "dds/validation.hpp"
#include "sample_messages.hpp"
#include "swap_msgs/wire_check.hpp"

namespace swap {
namespace {

using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSubType>
std::vector<uint8_t> wireBytes(const typename PubSubType::type& message) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&message);
  Payload payload(type.getSerializedSizeProvider(data)());
  EXPECT_TRUE(type.serialize(data, &payload));
  return {payload.data, payload.data + payload.length};
}

Payload payloadOf(const std::vector<uint8_t>& bytes) {
  Payload p(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), p.data);
  p.length = static_cast<uint32_t>(bytes.size());
  return p;
}

/// Whether the stock fastddsgen type support decodes the bytes, and whether it throws.
template <class PubSubType>
std::pair<bool, bool> stockDecode(const std::vector<uint8_t>& bytes) {
  PubSubType type;
  typename PubSubType::type message;
  auto payload = payloadOf(bytes);
  try {
    return {type.deserialize(&payload, &message), false};
  } catch (...) {
    return {false, true};
  }
}

// Calls f(sample, PubSubType tag) for the sample of every type.
template <class F>
void forEachSample(const testing::SampleSet& s, F&& f) {
  using namespace msgs;
  f(s.clock, sim::ClockPubSubType{});
  f(s.vehicle_state, vehicle::VehicleStatePubSubType{});
  f(s.path_command, vehicle::PathCommandPubSubType{});
  f(s.cloud, sensor::SegmentedCloudPubSubType{});
  f(s.camera, sensor::CameraViewPubSubType{});
  f(s.map_update, mapping::MapUpdatePubSubType{});
  f(s.map_snapshot, mapping::MapSnapshotPubSubType{});
  f(s.mesh, semantic::SemanticMeshPubSubType{});
  f(s.plan_request, planner::PlanRequestPubSubType{});
  f(s.plan_result, planner::PlanResultPubSubType{});
  f(s.mission_command, mission::MissionCommandPubSubType{});
  f(s.mission_status, mission::MissionStatusPubSubType{});
  f(s.heartbeat, health::HeartbeatPubSubType{});
  f(s.metrics, eval::EvalMetricsPubSubType{});
}

TEST(WireCheck, EverySampleOfEveryTypePassesInBothByteOrdersAndIsValid) {
  forEachSample(testing::makeSamples(), [](const auto& sample, auto tag) {
    using PubSubType = decltype(tag);
    using Message = typename PubSubType::type;
    const auto bytes = wireBytes<PubSubType>(sample);
    EXPECT_EQ(msgs::wireError<Message>(bytes.data(), bytes.size()), "") << PubSubType().getName();
    EXPECT_EQ(dds::invalid(sample), "") << PubSubType().getName();
    // The same sample big-endian, as another vendor on another host may send it.
    eprosima::fastcdr::FastBuffer buffer;
    eprosima::fastcdr::Cdr big(buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
    big.serialize_encapsulation();
    sample.serialize(big);
    const auto* b = reinterpret_cast<const uint8_t*>(buffer.getBuffer());
    EXPECT_EQ(msgs::wireError<Message>(b, big.getSerializedDataLength()), "") << PubSubType().getName();
  });
}

TEST(WireCheck, WhatThePeerOfTheIssueSentIsRefusedByName) {
  const auto set = testing::makeSamples();
  auto clock = wireBytes<msgs::sim::ClockPubSubType>(set.clock);
  clock.back() = 2;  // the boolean `paused`
  EXPECT_EQ(msgs::wireError<msgs::sim::Clock>(clock.data(), clock.size()), "paused: boolean byte 2 (expected 0 or 1)");
  EXPECT_TRUE(stockDecode<msgs::sim::ClockPubSubType>(clock).second) << "fastcdr throws on it";
  clock[0] = 0x7f;
  EXPECT_THAT(msgs::wireError<msgs::sim::Clock>(clock.data(), clock.size()), ::testing::HasSubstr("encapsulation 7f"));

  auto status = wireBytes<msgs::mission::MissionStatusPubSubType>(set.mission_status);
  // The mode is the first member after the header: an enum value beyond MissionMode's nine.
  const std::size_t mode_at = 4 + 8 + 4 + set.mission_status.header().frame_id().size() + 1;
  const std::size_t aligned = 4 + ((mode_at - 4 + 7) / 8) * 8 + 8;  // seq, then the enum
  status[aligned] = 42;
  EXPECT_EQ(msgs::wireError<msgs::mission::MissionStatus>(status.data(), status.size()),
            "mode: enum value 42 is not one of the 9 declared");

  auto mesh = wireBytes<msgs::semantic::SemanticMeshPubSubType>(set.mesh);
  mesh.resize(mesh.size() / 2);
  EXPECT_THAT(msgs::wireError<msgs::semantic::SemanticMesh>(mesh.data(), mesh.size()), ::testing::Not(::testing::IsEmpty()));
}

TEST(WireCheck, NamesTheElementOfASequenceThatIsMalformed) {
  auto status = testing::makeSamples().mission_status;
  ASSERT_GE(status.semantics().size(), 2u);
  status.semantics()[1].note(std::string("caf\xc3", 4));  // a cut UTF-8 sequence
  const auto bytes = wireBytes<msgs::mission::MissionStatusPubSubType>(status);
  EXPECT_EQ(msgs::wireError<msgs::mission::MissionStatus>(bytes.data(), bytes.size()),
            "semantics[1].note: string is not valid UTF-8");
}

// Every truncation and random byte flips of every sample: whenever the wire check passes, the
// stock decoder neither throws nor fails. (The converse need not hold: the check is stricter,
// e.g. about UTF-8 and enum values, which fastcdr does not look at.)
TEST(WireCheck, NoMutationThatPassesTheCheckMakesTheStockDecoderThrow) {
  std::mt19937 rng(7);
  int passed_mutations = 0, refused = 0;
  forEachSample(testing::makeSamples(), [&](const auto& sample, auto tag) {
    using PubSubType = decltype(tag);
    using Message = typename PubSubType::type;
    const auto bytes = wireBytes<PubSubType>(sample);
    auto check = [&](const std::vector<uint8_t>& mutated) {
      if (!msgs::wireError<Message>(mutated.data(), mutated.size()).empty()) {
        ++refused;
        return;
      }
      ++passed_mutations;
      const auto [decoded, threw] = stockDecode<PubSubType>(mutated);
      EXPECT_FALSE(threw) << PubSubType().getName();
      EXPECT_TRUE(decoded) << PubSubType().getName();
    };
    const std::size_t step = std::max<std::size_t>(1, bytes.size() / 300);
    for (std::size_t n = 0; n < bytes.size(); n += step) check({bytes.begin(), bytes.begin() + n});
    for (int k = 0; k < 300; ++k) {
      auto mutated = bytes;
      const int flips = 1 + int(rng() % 4);
      for (int f = 0; f < flips; ++f) {
        const std::size_t at = std::min(bytes.size() - 1, std::size_t(rng() % std::min<std::size_t>(bytes.size(), 512)));
        mutated[at] = static_cast<uint8_t>(rng());
      }
      check(mutated);
    }
  });
  EXPECT_GT(refused, 1000);
  EXPECT_GT(passed_mutations, 100);
}

TEST(SafeTypeSupport, RefusedBytesAreMarkedNotThrownAndAPayloadAboveTheLimitIsNotDecoded) {
  dds::SafeTypeSupport<msgs::sim::ClockPubSubType> type;
  auto bytes = wireBytes<msgs::sim::ClockPubSubType>(testing::makeSamples().clock);
  bytes.back() = 2;
  auto payload = payloadOf(bytes);
  dds::Received<msgs::sim::Clock> out;
  EXPECT_TRUE(type.deserialize(&payload, static_cast<msgs::sim::Clock*>(&out)));
  EXPECT_THAT(out.refused, ::testing::HasSubstr("boolean byte 2"));
  std::vector<uint8_t> huge(dds::maxWireBytes<msgs::sim::Clock>() + 1, 0);
  huge[1] = 1;
  auto big = payloadOf(huge);
  EXPECT_TRUE(type.deserialize(&big, static_cast<msgs::sim::Clock*>(&out)));
  EXPECT_THAT(out.refused, ::testing::HasSubstr("more than the 4096"));
  bytes.back() = 1;
  auto fine = payloadOf(bytes);
  EXPECT_TRUE(type.deserialize(&fine, static_cast<msgs::sim::Clock*>(&out)));
  EXPECT_EQ(out.refused, "");
  EXPECT_TRUE(out.paused());
}

TEST(Validation, NonFiniteQuantitiesAreRefusedWhereverTheIdlMeansOne) {
  const auto set = testing::makeSamples();
  const double nan = std::nan("");
  auto result = set.plan_result;  // five of these wedged the supervisor
  result.compute_time(nan);
  EXPECT_EQ(dds::invalid(result), "compute_time: nan is not a finite value");
  result = set.plan_result;
  result.cost(INFINITY);
  EXPECT_THAT(dds::invalid(result), ::testing::HasSubstr("cost"));
  result = set.plan_result;
  result.path()[0].z(nan);
  EXPECT_THAT(dds::invalid(result), ::testing::HasSubstr("path[0]"));
  auto state = set.vehicle_state;
  state.pose().orientation().w(2);
  EXPECT_THAT(dds::invalid(state), ::testing::HasSubstr("not a unit quaternion"));
  auto snapshot = set.map_snapshot;
  snapshot.resolution(nan);
  EXPECT_THAT(dds::invalid(snapshot), ::testing::HasSubstr("resolution"));
  snapshot = set.map_snapshot;
  snapshot.bounds_max().x(-5);
  EXPECT_THAT(dds::invalid(snapshot), ::testing::HasSubstr("an empty box"));
  auto mesh = set.mesh;
  mesh.faces()[0].v1(static_cast<uint32_t>(mesh.vertices().size()));
  EXPECT_THAT(dds::invalid(mesh), ::testing::HasSubstr("faces[0]: a vertex index beyond"));
  mesh = set.mesh;
  mesh.face_best_distance()[1] = static_cast<float>(nan);
  EXPECT_THAT(dds::invalid(mesh), ::testing::HasSubstr("face_best_distance[1]"));
  mesh = set.mesh;
  mesh.face_best_distance()[1] = INFINITY;  // never seen: allowed
  EXPECT_EQ(dds::invalid(mesh), "");
  auto clock = set.clock;
  clock.real_time_factor(-1);
  EXPECT_THAT(dds::invalid(clock), ::testing::HasSubstr("real_time_factor"));
  auto beat = set.heartbeat;
  beat.uptime(nan);
  EXPECT_THAT(dds::invalid(beat), ::testing::HasSubstr("uptime"));
  auto cloud = set.cloud;
  cloud.xyz().pop_back();
  EXPECT_THAT(dds::invalid(cloud), ::testing::HasSubstr("expected 3 per point"));
  cloud = set.cloud;
  cloud.xyz()[0] = static_cast<float>(nan);  // a point: the mapping's filter drops it alone
  EXPECT_EQ(dds::invalid(cloud), "");
}

// The supervisor's hold carries no path (id 0): it must reach the vehicle, a path without an id not.
TEST(Validation, AHoldNeedsNoPathIdAPathDoes) {
  msgs::vehicle::PathCommand hold;
  hold.header().frame_id("world");
  hold.mode(msgs::vehicle::PATH_HOLD);
  EXPECT_EQ(dds::invalid(hold), "");
  msgs::vehicle::PathCommand path = hold;
  path.mode(msgs::vehicle::PATH_REPLACE);
  EXPECT_THAT(dds::invalid(path), ::testing::HasSubstr("path_id: 0"));
}

TEST(Validation, SequencesBeyondTheBoundsAreRefused) {
  msgs::sensor::SegmentedCloud cloud;
  cloud.sensor_pose().orientation().w(1);
  cloud.semantic().resize(dds::bounds::kCloudPoints + 1);
  EXPECT_THAT(dds::invalid(cloud), ::testing::HasSubstr("semantic"));
  auto snapshot = testing::makeSamples().map_snapshot;
  snapshot.header().frame_id(std::string(dds::bounds::kText + 1, 'w'));
  EXPECT_THAT(dds::invalid(snapshot), ::testing::HasSubstr("header.frame_id"));
  auto status = testing::makeSamples().mission_status;
  status.timeline().resize(dds::bounds::kTimeline + 1);
  EXPECT_THAT(dds::invalid(status), ::testing::HasSubstr("timeline"));
  auto beat = testing::makeSamples().heartbeat;
  beat.status(std::string(dds::bounds::kText + 1, 's'));
  EXPECT_THAT(dds::invalid(beat), ::testing::HasSubstr("status"));
}

}  // namespace
}  // namespace swap
