// In-process tests of the DDS helpers over a real participant (intra-process delivery).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dds/endpoints.hpp"
#include "dds/raw.hpp"
#include "dds/security.hpp"
#include "core/config.hpp"
#include "dds/service.hpp"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/simPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap {
using namespace std::chrono_literals;

namespace {

// A domain no other running test holds: the flock protocol of tests/harness/swaptest.py
// (unique_domain), so these participants never meet a parallel integration test's services.
int heldTestDomain() {
  static const int domain = [] {
    const auto dir = std::filesystem::temp_directory_path() / "swap-test-domains";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    for (int i = 0; i < 200; ++i) {
      const int d = 1 + static_cast<int>((getpid() + i) % 200);
      const int fd = ::open((dir / (std::to_string(d) + ".lock")).c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // the fd stays open: held until exit
      ::close(fd);
    }
    ADD_FAILURE() << "all 200 test DDS domains are held (locks in " << dir << ")";
    return 0;
  }();
  return domain;
}

dds::ParticipantOptions testOptions() {
  dds::ParticipantOptions o;
  o.name = "dds_test";
  o.domain = heldTestDomain();
  return o;
}

}  // namespace

TEST(Participant, UnknownProfileIsAClearError) {
  auto options = testOptions();
  options.profile = "no_such_profile";
  try {
    dds::Participant p(options);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("profile 'no_such_profile' not found"));
  }
}

TEST(Participant, MissingProfilesFileIsAClearError) {
  auto options = testOptions();
  options.profiles = "/nonexistent/profiles.xml";
  EXPECT_THROW(dds::Participant p(options), std::runtime_error);
}

TEST(Participant, DomainFromEnvironmentIsValidated) {
  setenv("SWAP_DOMAIN_ID", "300", 1);
  EXPECT_THROW(dds::defaultDomain(), std::runtime_error);
  setenv("SWAP_DOMAIN_ID", "abc", 1);
  EXPECT_THROW(dds::defaultDomain(), std::runtime_error);
  setenv("SWAP_DOMAIN_ID", "17", 1);
  EXPECT_EQ(dds::defaultDomain(), 17);
  unsetenv("SWAP_DOMAIN_ID");
  EXPECT_EQ(dds::defaultDomain(), 0);
}

// Runs `role` in a child process (this one holds no participant yet: Fast DDS starts clean
// there) and returns its pid; the child exits with what `role` returns.
template <typename Role>
pid_t spawn(Role role) {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(role());
  return pid;
}

int waitStatus(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// A reader killed with SIGKILL leaves its shared-memory ports behind. A successor with the same
// participant id gets them reset by Fast DDS while the writer keeps the old segment: in a mission
// the restarted mapping never received again (integration.faults.kill_mapping hung on it). A
// swap participant skips the killed one's id, and receives.
TEST(Participant, ASuccessorSkipsTheIdOfAKilledReaderAndReceives) {
  constexpr int kFirstId = 17;  // held already if a run before left its zombie: then the next free
  const int domain = heldTestDomain();
  int stop[2], taken[2];
  ASSERT_EQ(::pipe(stop), 0);
  ASSERT_EQ(::pipe(taken), 0);
  auto options = [&](int id) {
    auto o = testOptions();
    o.participant_id = id;
    return o;
  };
  auto received = [&](int id, bool killed_then) {  // a clock sample within 20 s
    dds::Participant participant(options(id));
    if (!killed_then && participant.get().get_qos().wire_protocol().participant_id == id) return false;
    std::atomic<bool> got{false};
    dds::Reader<msgs::sim::ClockPubSubType> reader(
        participant, dds::topics::kClock, [&](const msgs::sim::Clock&, const dds::fdds::SampleInfo&) { got = true; });
    const bool ok = dds::waitForCount([&] { return got.load() ? 1 : 0; }, 1, 20s);
    if (killed_then) {
      const int32_t mine = participant.get().get_qos().wire_protocol().participant_id;
      if (!ok || ::write(taken[1], &mine, sizeof mine) != sizeof mine) return false;
      ::raise(SIGKILL);  // its participant still open
    }
    return ok;
  };
  const pid_t writer = spawn([&] {
    ::close(stop[1]);
    dds::Participant participant(options(kFirstId + 20));
    dds::Writer<msgs::sim::ClockPubSubType> clock(participant, dds::topics::kClock);
    pollfd until_closed{stop[0], POLLIN, 0};
    for (int64_t t = 1; ::poll(&until_closed, 1, 50) == 0; ++t) {
      msgs::sim::Clock tick;
      tick.time_ns(t);
      clock.write(tick);
    }
    return 0;
  });
  ::close(stop[0]);
  const pid_t killed = spawn([&] { return received(kFirstId, true) ? 0 : 1; });
  const int killed_status = waitStatus(killed);
  ASSERT_TRUE(WIFSIGNALED(killed_status))
      << "the first reader never received (exit " << WEXITSTATUS(killed_status) << ")";
  int32_t killed_id = -1;
  ASSERT_EQ(::read(taken[0], &killed_id, sizeof killed_id), static_cast<ssize_t>(sizeof killed_id));
  dds::fdds::DomainParticipantQos qos;
  EXPECT_TRUE(dds::participantPortsHeld(domain, killed_id, qos.wire_protocol().port));
  // The successor asks for the killed id first, takes another, and hears the writer.
  const pid_t successor = spawn([&] { return received(killed_id, false) ? 0 : 3; });
  const int successor_status = waitStatus(successor);
  ::close(stop[1]);
  waitStatus(writer);
  ASSERT_TRUE(WIFEXITED(successor_status));
  EXPECT_EQ(WEXITSTATUS(successor_status), 0) << "the successor took the killed id or never received";
}

TEST(Endpoints, ReliableCloudArrivesIntactInProcess) {
  dds::Participant participant(testOptions());
  std::atomic<int> received{0};
  msgs::sensor::SegmentedCloud sent;
  sent.sensor_pose().orientation().w(1);
  sent.xyz().assign(3000, 1.5f);
  sent.semantic().assign(1000, 3);
  sent.flags().assign(1000, 0);
  sent.header().seq(9);
  dds::Reader<msgs::sensor::SegmentedCloudPubSubType> reader(
      participant, dds::topics::kCloud, [&](const msgs::sensor::SegmentedCloud& c, const dds::fdds::SampleInfo&) {
        if (c == sent) ++received;
      });
  dds::Writer<msgs::sensor::SegmentedCloudPubSubType> writer(participant, dds::topics::kCloud);
  ASSERT_TRUE(writer.waitForReaders(1, 5s));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(writer.write(sent));
  EXPECT_TRUE(dds::waitForCount([&] { return received.load(); }, 5, 5s));
}

TEST(Endpoints, SamplesBeyondTheBoundsNeverReachTheHandler) {
  dds::Participant participant(testOptions());
  std::atomic<int> received{0};
  dds::Reader<msgs::vehicle::PathCommandPubSubType> reader(
      participant, dds::topics::kVehicleCommand,
      [&](const msgs::vehicle::PathCommand&, const dds::fdds::SampleInfo&) { ++received; });
  dds::Writer<msgs::vehicle::PathCommandPubSubType> writer(participant, dds::topics::kVehicleCommand);
  ASSERT_TRUE(writer.waitForReaders(1, 5s));
  msgs::vehicle::PathCommand huge;
  huge.path_id(1);
  huge.waypoints().resize(dds::bounds::kWaypoints + 1);
  EXPECT_THAT(dds::invalid(huge), testing::HasSubstr("waypoints: 100001 > 100000"));
  ASSERT_TRUE(writer.write(huge));
  msgs::vehicle::PathCommand fine;
  fine.path_id(2);
  fine.waypoints().resize(3);
  ASSERT_TRUE(writer.write(fine));
  ASSERT_TRUE(dds::waitForCount([&] { return received.load(); }, 1, 5s));
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(received.load(), 1);  // only the path within the bounds
  EXPECT_EQ(reader.refused(), 1u);
}

// The bytes of a valid sample, as Fast DDS puts them on the wire.
template <class PubSubType>
std::vector<uint8_t> wireBytes(const typename PubSubType::type& message) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&message);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  EXPECT_TRUE(type.serialize(data, &payload));
  return {payload.data, payload.data + payload.length};
}

TEST(Endpoints, MalformedBytesFromAnotherParticipantAreCountedWithTheirSenderAndNeverCrash) {
  // A peer that writes raw bytes under swap's type name, as a buggy or hostile one could: a
  // boolean byte of 2, a wrong encapsulation, a cut payload. fastcdr throws on the first two;
  // before the safe type support, that exception ended the receiving process.
  dds::Participant participant(testOptions());
  auto hostile_options = testOptions();
  hostile_options.name = "hostile_peer";
  dds::Participant hostile(hostile_options);
  dds::Rejections::process().clear();
  std::atomic<int> received{0};
  dds::Reader<msgs::sim::ClockPubSubType> reader(
      participant, dds::topics::kClock, [&](const msgs::sim::Clock& c, const dds::fdds::SampleInfo&) {
        EXPECT_EQ(c.time_ns(), 42u);
        ++received;
      });
  dds::RawWriter writer(hostile, dds::topics::kClock);
  // Best effort: both sides matched before the first sample, or it may go to nobody.
  ASSERT_TRUE(dds::waitForCount([&] { return writer.matchedReaders(); }, 1, 5s));
  ASSERT_TRUE(dds::waitForCount([&] { return reader.matchedWriters(); }, 1, 5s));
  msgs::sim::Clock tick;
  tick.time_ns(42);
  tick.paused(true);
  const auto good = wireBytes<msgs::sim::ClockPubSubType>(tick);
  auto send = [&](std::vector<uint8_t> bytes) {
    dds::RawSample sample{std::move(bytes), {}};
    ASSERT_TRUE(writer.write(sample));
    std::this_thread::sleep_for(50ms);  // best effort, keep last 1: one at a time
  };
  ASSERT_GE(good.size(), 13u);  // encapsulation, time_ns, paused
  auto bad_bool = good;
  bad_bool[good.size() - 1] = 2;  // `paused` is the last byte
  send(bad_bool);
  auto bad_encapsulation = good;
  bad_encapsulation[0] = 0x7f;
  send(bad_encapsulation);
  send({good.begin(), good.begin() + 9});
  send(good);
  ASSERT_TRUE(dds::waitForCount([&] { return received.load(); }, 1, 5s));
  ASSERT_TRUE(dds::waitForCount([&] { return static_cast<int>(reader.refused()); }, 3, 5s));
  EXPECT_EQ(received.load(), 1);
  const auto entries = dds::Rejections::process().top(8);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].topic, "swap/sim/clock");
  EXPECT_EQ(entries[0].sender, "unauthenticated:hostile_peer");
  EXPECT_EQ(entries[0].count, 3u);
  EXPECT_THAT(entries[0].last_reason, testing::HasSubstr("needs 8 bytes"));
}

// Fast DDS binds a type support to the topic name: a raw reader beside a typed one in one
// participant would have the typed support decode into its raw sample (a crash). Refused by name.
TEST(Endpoints, RawAndTypedEndpointsOfOneTopicNeedTwoParticipants) {
  dds::Participant participant(testOptions());
  dds::Reader<msgs::sim::ClockPubSubType> typed(participant, dds::topics::kClock,
                                                 [](const msgs::sim::Clock&, const dds::fdds::SampleInfo&) {});
  EXPECT_THROW(dds::RawReader(participant, dds::topics::kClock, [](const dds::RawSample&, const dds::fdds::SampleInfo&) {}),
               std::logic_error);
  dds::RawWriter raw(participant, dds::topics::kHealth);
  EXPECT_THROW(dds::Writer<msgs::health::HeartbeatPubSubType>(participant, dds::topics::kHealth), std::logic_error);
}

TEST(Endpoints, AHeartbeatWhoseKeyOverflowsItsBufferStillHasAnInstance) {
  // The generated getKey serializes the key into a fixed buffer and throws past its end; Fast
  // DDS calls it on the receive thread, and asserts on a complete sample it has no key for.
  msgs::health::Heartbeat beat;
  beat.service(std::string(5000, 'k'));
  msgs::health::HeartbeatPubSubType stock;
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
  EXPECT_ANY_THROW(stock.getKey(&beat, &handle, false));
  dds::SafeTypeSupport<msgs::health::HeartbeatPubSubType> type;
  ASSERT_TRUE(type.getKey(&beat, &handle, false));
  eprosima::fastrtps::rtps::InstanceHandle_t other;
  beat.service(std::string(5000, 'j'));
  ASSERT_TRUE(type.getKey(&beat, &other, false));
  EXPECT_NE(handle, other);
  beat.service("swap_mapping");  // short keys: exactly the generated code's
  ASSERT_TRUE(type.getKey(&beat, &handle, false));
  ASSERT_TRUE(stock.getKey(&beat, &other, false));
  EXPECT_EQ(handle, other);

  // And through a real reader, from a peer that sends no key hash of its own making.
  dds::Participant participant(testOptions());
  auto peer_options = testOptions();
  peer_options.name = "long_names";
  dds::Participant peer(peer_options);
  std::atomic<int> received{0};
  dds::Reader<msgs::health::HeartbeatPubSubType> reader(
      participant, dds::topics::kHealth,
      [&](const msgs::health::Heartbeat& h, const dds::fdds::SampleInfo&) { received += h.service().size() == 5000; });
  dds::Writer<msgs::health::HeartbeatPubSubType> writer(peer, dds::topics::kHealth);
  ASSERT_TRUE(writer.waitForReaders(1, 5s));
  beat.service(std::string(5000, 'k'));
  ASSERT_TRUE(writer.write(beat));
  EXPECT_TRUE(dds::waitForCount([&] { return received.load(); }, 1, 5s));
}

TEST(Endpoints, PollingReaderTakesSamples) {
  dds::Participant participant(testOptions());
  dds::Reader<msgs::sim::ClockPubSubType> reader(participant, dds::topics::kClock);
  dds::Writer<msgs::sim::ClockPubSubType> writer(participant, dds::topics::kClock);
  ASSERT_TRUE(writer.waitForReaders(1, 5s));
  msgs::sim::Clock tick;
  tick.time_ns(123);
  writer.write(tick);
  std::vector<msgs::sim::Clock> got;
  dds::waitForCount([&] {
    for (auto& m : reader.take()) got.push_back(m);
    return static_cast<int>(got.size());
  }, 1, 5s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].time_ns(), 123u);
}

TEST(Endpoints, AWorkerWaitsForSamplesAndTakesThemOneAtATime) {
  // The mapping's integration thread: samples wait in the reader's history until taken.
  dds::Participant participant(testOptions());
  dds::Reader<msgs::sensor::SegmentedCloudPubSubType> reader(participant, dds::topics::kCloud);
  dds::Writer<msgs::sensor::SegmentedCloudPubSubType> writer(participant, dds::topics::kCloud);
  ASSERT_TRUE(writer.waitForReaders(1, 5s));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(reader.waitForSample(50ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 45ms);
  msgs::sensor::SegmentedCloud cloud;
  cloud.sensor_pose().orientation().w(1);
  for (uint64_t seq = 1; seq <= 3; ++seq) {
    cloud.header().seq(seq);
    ASSERT_TRUE(writer.write(cloud));
  }
  std::vector<uint64_t> got;
  while (got.size() < 3 && reader.waitForSample(5s)) {
    const auto one = reader.take(1);
    ASSERT_EQ(one.size(), 1u);
    got.push_back(one[0].header().seq());
  }
  EXPECT_THAT(got, testing::ElementsAre(1u, 2u, 3u));  // in order, none lost
  EXPECT_FALSE(reader.waitForSample(10ms));
}

TEST(Endpoints, AReaderCreatedWhileLatchedSamplesWaitHandsThemOverSafely) {
  // A service that starts after the others meets their latched samples at once: its reader's
  // listener may run before the reader is created (intra-process: inside create_datareader). It
  // once took samples through the not yet assigned reader and crashed (SIGSEGV in Fast DDS).
  dds::Participant participant(testOptions());
  const dds::Topic<msgs::sim::ClockPubSubType> topic{"swap/test/latched", "reliable_latched"};
  dds::Writer<msgs::sim::ClockPubSubType> writer(participant, topic);
  msgs::sim::Clock tick;
  for (uint64_t t = 1; t <= 5; ++t) {
    tick.time_ns(t);
    ASSERT_TRUE(writer.write(tick));
  }
  for (int round = 0; round < 20; ++round) {
    std::atomic<int> got{0}, matched{-1};
    std::unique_ptr<dds::Reader<msgs::sim::ClockPubSubType>> reader;
    reader = std::make_unique<dds::Reader<msgs::sim::ClockPubSubType>>(
        participant, topic, [&](const msgs::sim::Clock&, const dds::fdds::SampleInfo&) {
          ++got;
          if (matched.load() < 0 && reader) matched = reader->matchedWriters();
        });
    EXPECT_TRUE(dds::waitForCount([&] { return got.load(); }, 1, 5s)) << "round " << round;
    EXPECT_EQ(reader->matchedWriters(), 1);
  }
}

TEST(Endpoints, ThrowingHandlerDoesNotStopDelivery) {
  dds::Participant participant(testOptions());
  std::atomic<int> calls{0};
  const dds::Topic<msgs::sim::ClockPubSubType> topic{"swap/test/throwing", "reliable_stream"};
  dds::Reader<msgs::sim::ClockPubSubType> reader(participant, topic,
                                           [&](const msgs::sim::Clock&, const dds::fdds::SampleInfo&) {
                                             ++calls;
                                             throw std::runtime_error("bad sample");
                                           });
  dds::Writer<msgs::sim::ClockPubSubType> writer(participant, topic);
  ASSERT_TRUE(writer.waitForReaders(1, 5s));
  msgs::sim::Clock tick;
  writer.write(tick);
  writer.write(tick);
  EXPECT_TRUE(dds::waitForCount([&] { return calls.load(); }, 2, 5s));
}

TEST(ServiceArgs, ParsesCommonOptionsAndTheServicesOwn) {
  const dds::ServiceCommandLine cli{"test", {{"--world", "world", "world file"}, {"--go", "auto_start", "go", true}}};
  int code = -1;
  const char* argv[] = {"svc", "--config", "a.yaml", "--domain", "5", "--clock", "sim", "--world", "w.yaml", "--go"};
  const auto args = dds::parseServiceArgs("svc", 10, const_cast<char**>(argv), cli, code);
  ASSERT_TRUE(args);
  EXPECT_EQ(args->config->string(), "a.yaml");
  EXPECT_EQ(*args->domain, 5);
  EXPECT_EQ(args->clock, "sim");
  ASSERT_EQ(args->overrides.size(), 2u);
  EXPECT_EQ(args->overrides[0].key, "world");
  EXPECT_EQ(args->overrides[0].value, "w.yaml");
  EXPECT_EQ(args->overrides[1].key, "auto_start");
  EXPECT_EQ(args->overrides[1].value, "true");
  // Malformed: an unknown clock, a missing value, a domain out of range or not a number, an
  // option nobody declared. Each is exit code 2 (a config error: systemd does not restart).
  for (std::vector<const char*> bad : {std::vector<const char*>{"svc", "--clock", "gps"}, {"svc", "--config"},
                                       {"svc", "--domain", "abc"}, {"svc", "--domain", "300"}, {"svc", "--wrld", "x"}}) {
    code = -1;
    EXPECT_FALSE(dds::parseServiceArgs("svc", static_cast<int>(bad.size()), const_cast<char**>(bad.data()), cli, code))
        << bad[1];
    EXPECT_EQ(code, dds::kExitConfig) << bad[1];
  }
  const char* help[] = {"svc", "--help"};
  EXPECT_FALSE(dds::parseServiceArgs("svc", 2, const_cast<char**>(help), cli, code));
  EXPECT_EQ(code, 0);
}

TEST(ServiceArgs, AnOverriddenKeyIsCheckedAndNamesTheOption) {
  auto config = core::Config::fromString("duration_s: 10\n", "sim.yaml");
  config.override("duration_s", "-1", "--duration");
  config.override("lidar.rate_hz", "5", "--lidar-rate");
  EXPECT_EQ(config.getDouble("lidar.rate_hz", {0.1, 100}), 5.0);
  try {
    config.getDouble("duration_s", {0, 1e7});
    FAIL() << "accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "command line --duration: key 'duration_s': must be in [0, 1e+07] (got -1)");
  }
}

TEST(ServiceArgs, AListOptionSetsAListAndIsCheckedAsOne) {
  auto config = core::Config::fromString("vehicle: {gimbal_pitch_range_deg: [-90, 30]}\n", "sim.yaml");
  config.override("vehicle.gimbal_pitch_range_deg", "0:0", "--gimbal", ':');
  EXPECT_EQ(config.getDoubles("vehicle.gimbal_pitch_range_deg", 2, {-90, 90}), (std::vector<double>{0, 0}));
  config.override("vehicle.gimbal_pitch_range_deg", "-10", "--gimbal", ':');
  EXPECT_THROW(config.getDoubles("vehicle.gimbal_pitch_range_deg", 2, {-90, 90}), core::ConfigError);
  config.override("vehicle.gimbal_pitch_range_deg", "-10:x", "--gimbal", ':');
  EXPECT_THROW(config.getDoubles("vehicle.gimbal_pitch_range_deg", 2, {-90, 90}), core::ConfigError);
}

}  // namespace swap

namespace swap {

TEST(Service, AnOverduePledgeWithholdsTheHeartbeat) {
  dds::ServiceArgs args;
  args.domain = heldTestDomain();
  dds::Service service("swap_pledge_test", args);
  std::atomic<int> beats{0};
  dds::Reader<msgs::health::HeartbeatPubSubType> health(
      service.participant(), dds::topics::kHealth, [&](const msgs::health::Heartbeat& hb, const dds::fdds::SampleInfo&) {
        if (hb.service() == "swap_pledge_test") ++beats;
      });
  service.ready();
  ASSERT_TRUE(dds::waitForCount([&] { return beats.load(); }, 2, 5s)) << "beats every 0.5 s";
  {
    const auto pledge = service.pledge("a plan", 200ms);
    EXPECT_EQ(service.overdueWork(), "");
    std::this_thread::sleep_for(400ms);  // the work hangs past its limit
    EXPECT_THAT(service.overdueWork(), testing::HasSubstr("a plan overdue by"));
    const int before = beats.load();
    std::this_thread::sleep_for(1200ms);
    EXPECT_LE(beats.load(), before + 1) << "at most a beat already on its way";
  }
  EXPECT_EQ(service.overdueWork(), "");
  const int after = beats.load();
  EXPECT_TRUE(dds::waitForCount([&] { return beats.load(); }, after + 2, 5s)) << "beats again once the work ended";
}


// ---- DDS-Security with a real PKI made by tools/pki/swap_pki.py ----

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::filesystem::temp_directory_path() / ("swap-dds-test-pki-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    const std::string tool = std::string("python3 ") + SWAP_SOURCE_DIR + "/tools/pki/swap_pki.py ";
    const std::string quiet = " >/dev/null 2>&1";
    ASSERT_EQ(std::system((tool + "init " + dir_.string() + " --table " + SWAP_SOURCE_DIR +
                           "/config/security/access.yaml" + quiet).c_str()), 0);
    for (const auto* issue : {"mapping --role robot", "planner --role robot", "ground --role ground"})
      ASSERT_EQ(std::system((tool + "issue " + issue + " --dir " + dir_.string() + quiet).c_str()), 0);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  void SetUp() override {
    setenv("SWAP_SECURITY", "on", 1);
    setenv("SWAP_PKI_DIR", dir_.c_str(), 1);
  }
  void TearDown() override {
    setenv("SWAP_SECURITY", "off", 1);
    unsetenv("SWAP_PKI_DIR");
  }
  static dds::ParticipantOptions as(const std::string& identity) {
    auto o = testOptions();
    o.identity = identity;
    return o;
  }
  static std::array<uint8_t, 12> prefixOf(dds::Participant& p) {
    std::array<uint8_t, 12> out{};
    const auto& prefix = p.get().guid().guidPrefix;
    std::copy(std::begin(prefix.value), std::end(prefix.value), out.begin());
    return out;
  }
  static inline std::filesystem::path dir_;
};

TEST_F(Security, TheGuidPrefixBindsTheCertificatesSubjectAndNoOther) {
  dds::Participant mapping(as("mapping"));
  ASSERT_TRUE(mapping.secure());
  EXPECT_THAT(mapping.securityState(), ::testing::HasSubstr("DDS-Security on: identity mapping (CN=mapping,OU=robot,O=swap)"));
  const auto prefix = prefixOf(mapping);
  EXPECT_TRUE(dds::subjectMatchesGuidPrefix("/O=swap/OU=robot/CN=mapping", prefix));
  // What another identity's token might claim, from this participant: not believed.
  EXPECT_FALSE(dds::subjectMatchesGuidPrefix("/O=swap/OU=robot/CN=planner", prefix));
  EXPECT_FALSE(dds::subjectMatchesGuidPrefix("/O=swap/OU=ground/CN=mapping", prefix));
  EXPECT_FALSE(dds::subjectMatchesGuidPrefix("/CN=mapping/OU=robot/O=swap", prefix));  // attribute order is DER's
  EXPECT_FALSE(dds::subjectMatchesGuidPrefix("CN=mapping,OU=robot,O=swap", prefix));
  dds::Participant planner(as("planner"));
  EXPECT_TRUE(dds::subjectMatchesGuidPrefix("/O=swap/OU=robot/CN=planner", prefixOf(planner)));
  EXPECT_FALSE(dds::subjectMatchesGuidPrefix("/O=swap/OU=robot/CN=mapping", prefixOf(planner)));
  // A plain participant's prefix (vendor id first, flag bit clear) backs no subject at all.
  setenv("SWAP_SECURITY", "off", 1);
  dds::Participant plain(testOptions());
  EXPECT_FALSE(dds::subjectMatchesGuidPrefix("/O=swap/OU=robot/CN=mapping", prefixOf(plain)));
  EXPECT_THAT(plain.securityState(), ::testing::HasSubstr("DDS-Security OFF"));
}

TEST_F(Security, WithoutAnExplicitSettingAParticipantRefusesToStart) {
  unsetenv("SWAP_SECURITY");
  try {
    dds::Participant p(testOptions());
    FAIL() << "a participant started without SWAP_SECURITY";
  } catch (const core::ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("SWAP_SECURITY"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("is not set"));
  }
}

TEST_F(Security, ARevokedCertificateIsRefusedAtStartNamingTheList) {
  const std::string tool = std::string("python3 ") + SWAP_SOURCE_DIR + "/tools/pki/swap_pki.py ";
  ASSERT_EQ(std::system((tool + "issue revoked_one --role operator --dir " + dir_.string() + " >/dev/null 2>&1").c_str()), 0);
  { dds::Participant before(as("revoked_one")); }
  ASSERT_EQ(std::system((tool + "revoke revoked_one --dir " + dir_.string() + " >/dev/null 2>&1").c_str()), 0);
  try {
    dds::Participant after(as("revoked_one"));
    FAIL() << "a revoked identity started";
  } catch (const core::ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("certificate revoked"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("identity_crl.pem"));
  }
  dds::Participant other(as("mapping"));  // the others are not affected
  EXPECT_TRUE(other.secure());
}

// Identities issued before the services read each other's heartbeats (a table whose swap/health
// readers leave the planner out): the service runs, without self-healing, rather than failing.
TEST_F(Security, AServiceWhosePermissionsPredateSelfHealingStillStarts) {
  const auto old = dir_.string() + "-old-table";
  std::filesystem::remove_all(old);
  const std::string table = old + ".yaml";
  const std::string tool = std::string("python3 ") + SWAP_SOURCE_DIR + "/tools/pki/swap_pki.py ";
  ASSERT_EQ(std::system(("sed 's/subscribe: \\[supervisor, sim, vehicle_px4, mapping, planner, /subscribe: [supervisor, "
                         "sim, vehicle_px4, mapping, /' " + std::string(SWAP_SOURCE_DIR) +
                         "/config/security/access.yaml > " + table).c_str()),
            0);
  ASSERT_EQ(std::system(("grep -q 'vehicle_px4, mapping, meshing' " + table).c_str()), 0) << "the table's line moved";
  ASSERT_EQ(std::system((tool + "init " + old + " --table " + table + " >/dev/null 2>&1 && " + tool +
                         "issue planner --role robot --dir " + old + " >/dev/null 2>&1").c_str()),
            0);
  setenv("SWAP_PKI_DIR", old.c_str(), 1);
  dds::ServiceArgs args;
  args.domain = testOptions().domain;
  EXPECT_NO_THROW({ dds::Service planner("swap_planner", args); });
  std::filesystem::remove_all(old);
  std::filesystem::remove(table);
}

}  // namespace swap
