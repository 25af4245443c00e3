// swap_hostile_peer: a DDS participant that sends what a buggy or hostile peer would, as raw
// bytes under each swap type's own name (dds/raw.hpp), to every topic of a live mission.
//
//   swap_hostile_peer [--seconds S] [--rate HZ] [--seed N] [--classes a,b,...] [--topics t,u,...]
//
// Classes (all by default), each made from the real sample of its type (sample_messages.hpp):
//   truncated      the payload cut short at a random byte
//   encapsulation  a wrong encapsulation header (PL_CDR, XCDR2, garbage)
//   boolean        a boolean byte other than 0 and 1
//   enum           an enum value beyond the declared ones
//   length         a sequence or string length beyond the payload
//   nonfinite      NaN, +-Inf or a huge value in a float or double
//   crafted        well-formed samples that once froze or exhausted a receiver, each sent once
//                  (a map snapshot with seq 2^64-2, one with 250 m bounds, one whose root is an
//                  occupied leaf; a heartbeat with a 5000-byte name)
// Every sample of the first six classes is one the receivers' checks refuse (the peer checks
// each against them before sending); the crafted ones are left to the receivers' own rules.
// Prints one line per topic: "hostile <topic>: <class> <n> ..." and exits 0.
// Under DDS-Security (SWAP_SECURITY=on, SWAP_IDENTITY) topics the identity may not write are
// skipped with a note.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/cli.hpp"
#include "dds/endpoints.hpp"
#include "dds/raw.hpp"
#include "dds/type_support.hpp"
#include "sample_messages.hpp"
#include "swap_msgs/wire_check.hpp"

using namespace std::chrono_literals;

namespace swap {
namespace {

using Bytes = std::vector<uint8_t>;
using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;
const std::vector<std::string> kClasses = {"truncated", "encapsulation", "boolean", "enum", "length", "nonfinite",
                                           "crafted"};

template <class PubSubType>
Bytes wireBytes(const typename PubSubType::type& message) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&message);
  Payload payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("cannot serialise a sample");
  return {payload.data, payload.data + payload.length};
}

/// Whether a receiver refuses these bytes (the same checks every Reader applies).
template <class PubSubType>
bool refused(const Bytes& bytes) {
  dds::SafeTypeSupport<PubSubType> type;
  Payload payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  dds::Received<typename PubSubType::type> out;
  type.deserialize(&payload, static_cast<typename PubSubType::type*>(&out));
  return !out.refused.empty() || !dds::invalid(static_cast<const typename PubSubType::type&>(out)).empty();
}

/// One topic's sender: its valid sample, the values in it, and the mutations of each class.
class Target {
 public:
  virtual ~Target() = default;
  virtual std::string topic() const = 0;
  /// A sample of `cls` ("" bytes when the type has no value of that kind), refused by receivers.
  virtual Bytes make(const std::string& cls, std::mt19937_64& rng) = 0;
  virtual std::vector<Bytes> crafted() { return {}; }
  virtual bool send(Bytes bytes) = 0;
};

template <class PubSubType>
class TypedTarget : public Target {
 public:
  using Message = typename PubSubType::type;
  TypedTarget(dds::Participant& p, const dds::Topic<PubSubType>& topic, const Message& sample)
      : name_(topic.name), writer_(p, topic), valid_(wireBytes<PubSubType>(sample)),
        fields_(msgs::fieldMap<Message>(valid_.data(), valid_.size())) {
    if (fields_.empty()) throw std::logic_error("the sample of " + name_ + " does not pass its own wire check");
  }
  std::string topic() const override { return name_; }
  bool send(Bytes bytes) override {
    dds::RawSample sample{std::move(bytes), {}};
    sample.key[0] = 0xA5;  // one instance of the keyed topics, apart from the services' own
    return writer_.write(sample);
  }

  Bytes make(const std::string& cls, std::mt19937_64& rng) override {
    for (int attempt = 0; attempt < 50; ++attempt) {
      Bytes b = mutate(cls, rng);
      if (b.empty()) return b;  // the type has nothing of this kind
      // RTPS pads a payload to 4 bytes with zeros: a cut of a NUL-terminated string's last byte
      // arrives whole again. Both forms must be refused.
      Bytes padded = b;
      padded.resize((b.size() + 3) / 4 * 4, 0);
      if (refused<PubSubType>(b) && refused<PubSubType>(padded)) return b;
    }
    return {};
  }

 protected:
  Bytes mutate(const std::string& cls, std::mt19937_64& rng) {
    Bytes b = valid_;
    auto pick = [&](std::initializer_list<msgs::WireField::Kind> kinds) -> const msgs::WireField* {
      std::vector<const msgs::WireField*> of;
      for (const auto& f : fields_)
        for (const auto k : kinds)
          if (f.kind == k) of.push_back(&f);
      return of.empty() ? nullptr : of[rng() % of.size()];
    };
    auto element = [&](const msgs::WireField& f) { return f.offset + f.size * uint32_t(rng() % f.count); };
    if (cls == "truncated") {
      b.resize(rng() % (b.size() - 3));
    } else if (cls == "encapsulation") {
      static const uint8_t headers[][2] = {{0, 2}, {0, 3}, {0, 6}, {0, 7}, {0, 10}, {1, 0}, {0x7f, 0x7f}, {0xff, 1}};
      const auto& h = headers[rng() % std::size(headers)];
      b[0] = h[0], b[1] = h[1];
    } else if (cls == "boolean") {
      const auto* f = pick({msgs::WireField::kBoolean});
      if (!f) return {};
      b[element(*f)] = static_cast<uint8_t>(2 + rng() % 254);
    } else if (cls == "enum") {
      const auto* f = pick({msgs::WireField::kEnum});
      if (!f) return {};
      const uint32_t v = 9 + uint32_t(rng() % 1000) * (rng() % 2 ? 1u : 4'000'000u);
      std::memcpy(&b[f->offset], &v, 4);
    } else if (cls == "length") {
      const auto* f = pick({msgs::WireField::kLength});
      if (!f) return {};
      const uint32_t v = rng() % 2 ? 0xFFFFFFFFu : uint32_t(b.size() + rng() % 4096);
      std::memcpy(&b[f->offset], &v, 4);
    } else if (cls == "nonfinite") {
      const auto* f = pick({msgs::WireField::kFloat});
      if (!f) return {};
      const uint32_t at = element(*f);
      static const double values[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 1e13};
      const double v = values[rng() % std::size(values)];
      if (f->size == 8) {
        std::memcpy(&b[at], &v, 8);
      } else {
        const float x = std::isfinite(v) ? (v > 0 ? 1e30f : -1e30f) : static_cast<float>(v);
        std::memcpy(&b[at], &x, 4);
      }
    }
    return b;
  }

  std::string name_;
  dds::RawWriter writer_;
  Bytes valid_;
  std::vector<msgs::WireField> fields_;
};

/// An octree stream (full format) of a single node: the root, with the given log-odds and no
/// children. As an occupied leaf it stands for all 2^48 voxels of the tree.
std::vector<uint8_t> rootLeaf(float log_odds) {
  const std::string head = "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.2\ndata\n";
  std::vector<uint8_t> s(head.begin(), head.end());
  const auto* v = reinterpret_cast<const uint8_t*>(&log_odds);
  s.insert(s.end(), v, v + 4);
  s.push_back(0);
  return s;
}

class SnapshotTarget : public TypedTarget<msgs::mapping::MapSnapshotPubSubType> {
 public:
  using TypedTarget::TypedTarget;
  std::vector<Bytes> crafted() override {
    using msgs::mapping::MapSnapshotPubSubType;
    std::vector<Bytes> out;
    auto s = testing::makeSamples().map_snapshot;
    s.resolution(0.2);
    s.octree({});  // an empty tree
    s.seq(~uint64_t(0) - 1);  // froze every replica: every real sample after it was older
    out.push_back(wireBytes<MapSnapshotPubSubType>(s));
    s.seq((uint64_t(977) << 40) | 1);
    s.bounds_min().x(-125), s.bounds_min().y(-125), s.bounds_min().z(-125);
    s.bounds_max().x(125), s.bounds_max().y(125), s.bounds_max().z(125);  // a 2 GB grid in the planner
    out.push_back(wireBytes<MapSnapshotPubSubType>(s));
    s.bounds_min().x(-1), s.bounds_min().y(-1), s.bounds_min().z(-1);
    s.bounds_max().x(1), s.bounds_max().y(1), s.bounds_max().z(1);
    s.seq((uint64_t(978) << 40) | 1);
    s.octree(rootLeaf(3.5f));  // 2^48 occupied voxels in one leaf: swap_ground's /api/map walked them
    out.push_back(wireBytes<MapSnapshotPubSubType>(s));
    return out;
  }
};

class HeartbeatTarget : public TypedTarget<msgs::health::HeartbeatPubSubType> {
 public:
  HeartbeatTarget(dds::Participant& p, const dds::Topic<msgs::health::HeartbeatPubSubType>& topic,
                  const msgs::health::Heartbeat& sample, std::string impersonated)
      : TypedTarget(p, topic, sample), impersonated_(std::move(impersonated)) {}
  std::vector<Bytes> crafted() override {
    auto h = testing::makeSamples().heartbeat;
    h.service(std::string(5000, 'k'));  // longer than the key buffer of the generated getKey
    std::vector<Bytes> out = {wireBytes<msgs::health::HeartbeatPubSubType>(h)};
    // Well-formed beats in another service's name saying it stops: only the sender's
    // authenticated identity tells them apart (the supervisor's heartbeat-origin check).
    if (!impersonated_.empty())
      for (int i = 0; i < 5; ++i) {
        auto forged = testing::makeSamples().heartbeat;
        forged.service(impersonated_);
        forged.state(msgs::health::SERVICE_STOPPING);
        out.push_back(wireBytes<msgs::health::HeartbeatPubSubType>(forged));
      }
    return out;
  }

 private:
  std::string impersonated_;
};

struct Options {
  double seconds = 20;
  double rate_hz = 200;
  uint64_t seed = 1;
  std::vector<std::string> classes = kClasses;
  std::vector<std::string> topics;  // all when empty
  std::string impersonate;           // crafted heartbeats in this service's name, SERVICE_STOPPING
  std::string beat_as;               // instead: well-formed heartbeats of this service ...
  std::vector<std::string> hears;    // ... that hear these services (and no other)
};

// A peer that hears some services and is deaf to the rest: what one side of a pair left silent
// by Fast DDS 2.9.1's secure discovery race looks like to the other services' self-healing.
int beatAs(const Options& o) {
  dds::ParticipantOptions po;
  po.name = o.beat_as;
  dds::Participant participant(po);
  dds::Writer<msgs::health::HeartbeatPubSubType> writer(participant, dds::topics::kHealth);
  msgs::health::Heartbeat hb;
  hb.service(o.beat_as);
  hb.state(msgs::health::SERVICE_READY);
  hb.status("hears only some");
  hb.heard(o.hears);
  const auto start = std::chrono::steady_clock::now();
  std::printf("beating as %s, hearing %zu services\n", o.beat_as.c_str(), o.hears.size());
  std::fflush(stdout);
  for (uint64_t seq = 1; std::chrono::steady_clock::now() - start < std::chrono::duration<double>(o.seconds); ++seq) {
    hb.header().seq(seq);
    writer.write(hb);
    std::this_thread::sleep_for(500ms);
  }
  return 0;
}

int run(const Options& o) {
  dds::ParticipantOptions po;
  po.name = "swap_hostile_peer";
  dds::Participant participant(po);
  const auto samples = testing::makeSamples();
  std::vector<std::unique_ptr<Target>> targets;
  auto wanted = [&](std::string_view topic) {
    return o.topics.empty() || std::find(o.topics.begin(), o.topics.end(), topic) != o.topics.end();
  };
  auto add = [&](auto make) {
    try {
      targets.push_back(make());
    } catch (const std::runtime_error& e) {  // no permission for the topic under DDS-Security
      std::printf("hostile: skipping a topic: %s\n", e.what());
    }
  };
  namespace t = dds::topics;
  using namespace msgs;
  auto plain = [&](const auto& topic, const auto& sample) {
    using PubSub = typename std::decay_t<decltype(topic)>::PubSubType;
    if (wanted(topic.name))
      add([&] { return std::make_unique<TypedTarget<PubSub>>(participant, topic, sample); });
  };
  plain(t::kClock, samples.clock);
  plain(t::kVehicleState, samples.vehicle_state);
  plain(t::kVehicleCommand, samples.path_command);
  plain(t::kCloud, samples.cloud);
  plain(t::kCamera, samples.camera);
  plain(t::kMapUpdate, samples.map_update);
  plain(t::kSemanticPoints, samples.cloud);
  if (wanted(t::kMapSnapshot.name))
    add([&] { return std::make_unique<SnapshotTarget>(participant, t::kMapSnapshot, samples.map_snapshot); });
  plain(t::kSemanticMesh, samples.mesh);
  plain(t::kPlanRequest, samples.plan_request);
  plain(t::kPlanResult, samples.plan_result);
  plain(t::kMissionCommand, samples.mission_command);
  plain(t::kMissionStatus, samples.mission_status);
  if (wanted(t::kHealth.name))
    add([&] { return std::make_unique<HeartbeatTarget>(participant, t::kHealth, samples.heartbeat, o.impersonate); });
  plain(t::kEvalMetrics, samples.metrics);
  if (targets.empty()) {
    std::fprintf(stderr, "swap_hostile_peer: no topic to send to\n");
    return 1;
  }
  std::this_thread::sleep_for(2s);  // discovery
  std::mt19937_64 rng(o.seed);
  std::map<std::string, std::map<std::string, uint64_t>> sent;
  std::vector<std::pair<Target*, Bytes>> crafted;
  if (std::find(o.classes.begin(), o.classes.end(), "crafted") != o.classes.end())
    for (auto& target : targets)
      for (auto& bytes : target->crafted()) crafted.emplace_back(target.get(), std::move(bytes));
  std::vector<std::string> classes;
  for (const auto& c : o.classes)
    if (c != "crafted") classes.push_back(c);
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  auto next = start;
  std::size_t crafted_sent = 0;
  for (uint64_t i = 0; std::chrono::steady_clock::now() - start < std::chrono::duration<double>(o.seconds); ++i) {
    // The crafted samples one by one, spread over the run; the malformed ones in between.
    const double share = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / o.seconds;
    if (crafted_sent < crafted.size() && share >= double(crafted_sent + 1) / double(crafted.size() + 1)) {
      auto& [target, bytes] = crafted[crafted_sent++];
      if (target->send(bytes)) ++sent[target->topic()]["crafted"];
    } else if (!classes.empty()) {
      Target& target = *targets[i % targets.size()];
      const std::string& cls = classes[(i / targets.size()) % classes.size()];
      Bytes bytes = target.make(cls, rng);
      if (!bytes.empty() && target.send(std::move(bytes))) ++sent[target.topic()][cls];
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  for (const auto& [topic, by_class] : sent) {
    std::ostringstream line;
    line << "hostile " << topic << ":";
    for (const auto& [cls, n] : by_class) line << " " << cls << " " << n;
    std::printf("%s\n", line.str().c_str());
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace
}  // namespace swap

int main(int argc, char** argv) {
  CLI::App app("swap_hostile_peer: malformed and crafted samples to every swap topic, or a half-deaf peer",
               "swap_hostile_peer");
  swap::Options o;
  app.add_option("--seconds", o.seconds, "[s] for this long")->check(swap::core::positiveNumber());
  app.add_option("--rate", o.rate_hz, "[Hz] samples per second, all topics")->check(swap::core::positiveNumber());
  app.add_option("--seed", o.seed, "of the mutations");
  app.add_option("--classes", o.classes, "of samples (default: all)")->delimiter(',')->check(CLI::IsMember(swap::kClasses));
  app.add_option("--topics", o.topics, "to send to (default: all)")->delimiter(',');
  app.add_option("--impersonate", o.impersonate,
                 "with the crafted samples: well-formed heartbeats in this service's name saying it stops");
  app.add_option("--beat-as", o.beat_as,
                 "instead: well-formed heartbeats of this service (with its identity) that hear only --hears");
  app.add_option("--hears", o.hears, "the services --beat-as lists as heard")->delimiter(',');
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  try {
    return o.beat_as.empty() ? swap::run(o) : swap::beatAs(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swap_hostile_peer: %s\n", e.what());
    return 1;
  }
}
