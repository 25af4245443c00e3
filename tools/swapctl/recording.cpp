#include "recording.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "dds/endpoints.hpp"
#include "dds/raw.hpp"
#include "core/clock.hpp"
#include "dds/topics.hpp"
#include "foxglove/scene_builder.hpp"
#include "mcap/mcap.hpp"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/idl_schemas.hpp"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/simPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap::recording {
namespace {

using Clock = std::chrono::steady_clock;

// Unix time, as Foxglove and MCAP readers expect it.
uint64_t unixNs() {
  static const core::WallClock wall;
  return wall.now();
}

/// A topic's DDS QoS, as the channel's metadata says it (what a player or another tool needs to
/// publish it again with the same semantics).
mcap::Metadata qosMetadata(const dds::fdds::DataReaderQos& q, std::string_view profile, const std::string& type) {
  using namespace eprosima::fastdds::dds;
  const auto& h = q.history();
  return {{"dds_type", type},
          {"qos_profile", std::string(profile)},
          {"reliability", q.reliability().kind == RELIABLE_RELIABILITY_QOS ? "reliable" : "best_effort"},
          {"durability", q.durability().kind == TRANSIENT_LOCAL_DURABILITY_QOS ? "transient_local" : "volatile"},
          {"history", h.kind == KEEP_ALL_HISTORY_QOS ? "keep_all" : "keep_last " + std::to_string(h.depth)}};
}

struct AnyWriter {
  virtual ~AnyWriter() = default;
  /// Decodes one recorded sample and publishes it; false if it does not decode.
  virtual bool write(const std::vector<uint8_t>& bytes) = 0;
  virtual void waitForAcknowledgments(std::chrono::milliseconds timeout) = 0;
};

/// Publishes recorded bytes after the checks every reader makes (a recording is input from outside).
template <class PubSubType>
struct TypedWriter : AnyWriter {
  TypedWriter(dds::Participant& p, const dds::Topic<PubSubType>& spec) : writer(p, spec) {}
  bool write(const std::vector<uint8_t>& bytes) override {
    // A recording is input from outside: hold it to what every reader holds samples to.
    const auto message = dds::decodeChecked<PubSubType>(bytes);
    return message && writer.write(*message);
  }
  void waitForAcknowledgments(std::chrono::milliseconds timeout) override { writer.waitForAcknowledgments(timeout); }
  dds::Writer<PubSubType> writer;
};

/// Feeds the scene with a sample of the topics it is drawn from (others: nothing).
template <class PubSubType>
void feedScene(foxglove::SceneBuilder& scene, const std::vector<uint8_t>& bytes) {
  using namespace msgs;
  const auto feed = [&](auto&& apply) {
    if (auto m = dds::decodeChecked<PubSubType>(bytes)) apply(*m);
  };
  if constexpr (std::is_same_v<PubSubType, semantic::SemanticMeshPubSubType>)
    feed([&](const auto& m) { scene.onMesh(m); });
  else if constexpr (std::is_same_v<PubSubType, vehicle::VehicleStatePubSubType>)
    feed([&](const auto& m) { scene.onVehicle(m); });
  else if constexpr (std::is_same_v<PubSubType, sensor::CameraViewPubSubType>)
    feed([&](const auto& m) { scene.onCamera(m); });
  else if constexpr (std::is_same_v<PubSubType, mission::MissionStatusPubSubType>)
    feed([&](const auto& m) { scene.onStatus(m); });
  else if constexpr (std::is_same_v<PubSubType, vehicle::PathCommandPubSubType>)
    feed([&](const auto& m) { scene.onPathCommand(m); });
  else if constexpr (std::is_same_v<PubSubType, mapping::MapSnapshotPubSubType>)
    feed([&](const auto& m) { scene.onSnapshot(m); });
  else if constexpr (std::is_same_v<PubSubType, mapping::MapUpdatePubSubType>)
    feed([&](const auto& m) { scene.onUpdate(m); });
}

/// One topic of swap: its name, QoS profile and type, a factory of its (checked) writer, and
/// what its samples add to the 3D scene.
struct Channel {
  std::string_view name, qos;
  dds::RawType type;
  std::function<std::unique_ptr<AnyWriter>(dds::Participant&)> writer;
  void (*scene)(foxglove::SceneBuilder&, const std::vector<uint8_t>&);
};

template <class PubSubType>
Channel channel(const dds::Topic<PubSubType>& spec) {
  return {spec.name, spec.qos, dds::rawTypeOf<PubSubType>(),
          [spec](dds::Participant& p) { return std::make_unique<TypedWriter<PubSubType>>(p, spec); },
          &feedScene<PubSubType>};
}

const std::vector<Channel>& channels() {
  static const std::vector<Channel> all = [] {
    std::vector<Channel> v;
    dds::topics::forEach([&](const auto& spec) { v.push_back(channel(spec)); });
    return v;
  }();
  return all;
}

/// The 3D scene recorded beside the topics, on the channels swap_foxglove serves it on, so an
/// MCAP opened in Foxglove shows the mission in 3D. Fed from the recorded samples.
class SceneRecorder {
 public:
  explicit SceneRecorder(mcap::Writer& writer) : writer_(writer), builder_(params()) {
    std::map<std::string, uint16_t> schemas;
    for (const auto& c : foxglove::kSceneChannels) {
      auto& schema = schemas[c.schema_name];
      if (!schema) schema = writer.addSchema(c.schema_name, "omgidl", std::string(msgs::idlSchema(c.schema_name)));
      channels_.push_back(writer.addChannel(c.topic, schema, "cdr", {{"source", "swapctl record: swap's 3D scene"}}));
    }
  }
  foxglove::SceneBuilder& builder() { return builder_; }
  /// Records what changed in the scene since the last call.
  void step() {
    const uint64_t now = unixNs();
    for (const auto& m : builder_.step(now, std::vector<bool>(channels_.size(), true)))
      writer_.write(channels_[m.channel], now, now, m.bytes.data(), m.bytes.size());
  }

 private:
  static foxglove::SceneParams params() {
    foxglove::SceneParams p;
    p.mesh_resend_s = 30;  // a reader that seeks finds every mesh within 30 s before
    p.map_period_s = 5;
    p.map_unchanged_too = false;
    return p;
  }
  mcap::Writer& writer_;
  foxglove::SceneBuilder builder_;
  std::vector<uint16_t> channels_;
};

/// Whether a MissionStatus sample (raw bytes) says the mission is over; false if it does not decode.
bool missionOver(const std::vector<uint8_t>& bytes) {
  const auto status = dds::decodeChecked<msgs::mission::MissionStatusPubSubType>(bytes);
  return status && (status->mode() == msgs::mission::MODE_DONE || status->mode() == msgs::mission::MODE_ABORTED);
}

}  // namespace

std::vector<std::string> topicNames() {
  std::vector<std::string> names;
  for (const Channel& c : channels()) names.emplace_back(c.name);
  return names;
}

int record(dds::Participant& participant, const RecordOptions& options, const volatile std::sig_atomic_t& stop) {
  const auto names = topicNames();
  for (const std::string& name : options.exclude) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::fprintf(stderr, "swapctl record: --exclude %s: no such topic (topics: swapctl record --help)\n", name.c_str());
      return 2;
    }
  }
  const auto compression = mcap::parseCompression(options.compression);
  if (!compression) {
    std::fprintf(stderr, "swapctl record: --compression %s: one of zstd, lz4, none\n", options.compression.c_str());
    return 2;
  }
  mcap::WriterOptions writer_options;
  writer_options.compression = *compression;
  writer_options.library = "swapctl record";
  std::unique_ptr<mcap::Writer> writer;
  try {
    writer = std::make_unique<mcap::Writer>(options.path, writer_options);
  } catch (const mcap::Error& e) {
    std::fprintf(stderr, "swapctl record: %s\n", e.what());
    return 1;
  }
  std::atomic<bool> done{false}, failed{false};
  std::unique_ptr<SceneRecorder> scene = options.scene ? std::make_unique<SceneRecorder>(*writer) : nullptr;
  std::vector<std::unique_ptr<dds::RawReader>> readers;
  for (const Channel& c : channels()) {
    if (std::find(options.exclude.begin(), options.exclude.end(), c.name) != options.exclude.end()) continue;
    const auto schema = writer->addSchema(c.type.name, "omgidl", std::string(msgs::idlSchema(c.type.name)));
    // The QoS the reader gets (its XML profile), into the channel's metadata.
    dds::fdds::DataReaderQos qos;
    participant.subscriber().get_datareader_qos_from_profile(std::string(c.qos) + "_reader", qos);
    const uint16_t id = writer->addChannel(std::string(c.name), schema, "cdr", qosMetadata(qos, c.qos, c.type.name));
    const bool is_status = c.name == dds::topics::kMissionStatus.name;
    readers.push_back(std::make_unique<dds::RawReader>(
        participant, c.name, c.qos, c.type,
        [&writer, &done, &failed, &scene, &c, id, is_status](const dds::RawSample& sample,
                                                             const dds::fdds::SampleInfo& info) {
          const uint64_t published = static_cast<uint64_t>(info.source_timestamp.to_ns());
          try {
            writer->write(id, unixNs(), published, sample.bytes.data(), sample.bytes.size());
          } catch (const mcap::Error& e) {
            if (!failed.exchange(true)) std::fprintf(stderr, "swapctl record: %s\n", e.what());
          }
          if (scene) c.scene(scene->builder(), sample.bytes);
          if (is_status && missionOver(sample.bytes)) done = true;
        }));
  }
  std::fprintf(stderr, "swapctl record: %zu topics on domain %d into %s (MCAP, %s)\n", readers.size(),
               participant.domain(), options.path.c_str(), options.compression.c_str());
  const auto started = Clock::now();
  auto next_scene = started;
  while (!stop && !failed && !(options.until_done && done)) {
    if (options.duration_s > 0 && Clock::now() - started >= std::chrono::duration<double>(options.duration_s)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (scene && Clock::now() >= next_scene) {
      next_scene += std::chrono::milliseconds(200);  // 5 Hz, as swap_foxglove serves it
      try {
        scene->step();
      } catch (const mcap::Error& e) {
        if (!failed.exchange(true)) std::fprintf(stderr, "swapctl record: %s\n", e.what());
      }
    }
  }
  readers.clear();  // no callback runs past here
  if (scene && !failed) scene->step();  // the scene as the last samples left it
  try {
    writer->close();
  } catch (const mcap::Error& e) {
    std::fprintf(stderr, "swapctl record: %s\n", e.what());
    return 1;
  }
  const auto totals = writer->totals();
  std::fprintf(stderr, "swapctl record: %llu samples, %.1f MB of samples in %.1f MB (%llu chunks)\n",
               static_cast<unsigned long long>(totals.messages), double(totals.message_bytes) / 1e6,
               double(totals.file_bytes) / 1e6, static_cast<unsigned long long>(totals.chunks));
  return failed ? 1 : 0;
}

namespace {

/// The writers for the recording's channels this swapctl knows (by topic and type), null for others.
std::map<uint16_t, std::unique_ptr<AnyWriter>> writersFor(dds::Participant& participant, const mcap::Reader& reader) {
  std::map<uint16_t, std::unique_ptr<AnyWriter>> writers;
  for (const auto& [id, ch] : reader.channels()) {
    const auto schema = reader.schemas().find(ch.schema_id);
    const std::string type = schema == reader.schemas().end() ? "" : schema->second.name;
    const auto it = std::find_if(channels().begin(), channels().end(),
                                 [&](const Channel& c) { return c.name == ch.topic && c.type.name == type; });
    const bool scene = type.rfind("foxglove::", 0) == 0;  // the recorder's 3D scene: for Foxglove, not DDS
    if ((it == channels().end() || ch.message_encoding != "cdr") && !scene)
      std::fprintf(stderr, "swapctl play: skipping channel %s (%s, %s): not one of swap's\n", ch.topic.c_str(),
                   type.c_str(), ch.message_encoding.c_str());
    writers[id] = it == channels().end() || ch.message_encoding != "cdr" ? nullptr : it->writer(participant);
  }
  return writers;
}

}  // namespace

int play(dds::Participant& participant, const PlayOptions& options, const volatile std::sig_atomic_t& stop) {
  uint64_t played = 0, undecodable = 0;
  std::map<uint16_t, std::unique_ptr<AnyWriter>> writers;
  int code = 0;
  try {
    mcap::Reader reader(options.path);
    mcap::Message m;
    bool more = reader.next(m);  // the channels before the first message are known now
    writers = writersFor(participant, reader);
    // Discovery: give the readers a moment to match, or volatile samples go to nobody.
    const auto discovery_end = Clock::now() + std::chrono::duration<double>(options.discovery_s);
    while (Clock::now() < discovery_end && !stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto started = Clock::now();
    const uint64_t t0 = more ? m.log_time : 0;
    for (; more && !stop; more = reader.next(m)) {
      if (options.rate > 0 && m.log_time > t0) {
        std::this_thread::sleep_until(started + std::chrono::nanoseconds(uint64_t(double(m.log_time - t0) / options.rate)));
      }
      if (!writers.count(m.channel_id)) writers = writersFor(participant, reader);  // a channel added later
      AnyWriter* w = writers[m.channel_id].get();
      if (!w) continue;
      if (w->write(m.data)) {
        ++played;
      } else {
        ++undecodable;
      }
    }
    if (!reader.truncated().empty())
      std::fprintf(stderr, "swapctl play: the recording is %s (not closed: the recorder was killed?); played up to it\n",
                   reader.truncated().c_str());
  } catch (const mcap::Error& e) {
    std::fprintf(stderr, "swapctl play: %s; stopped there\n", e.what());
    code = 2;
  }
  // Reliable readers get the last samples before the writers go (5 s for all of them at most).
  const auto acks_end = Clock::now() + std::chrono::seconds(5);
  for (const auto& [id, w] : writers) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(acks_end - Clock::now());
    if (w && left.count() > 0) w->waitForAcknowledgments(left);
  }
  std::fprintf(stderr, "swapctl play: %llu samples played, %llu not decodable or beyond bounds\n",
               static_cast<unsigned long long>(played), static_cast<unsigned long long>(undecodable));
  if (code != 0 && played == 0) return code;
  const auto linger_end = Clock::now() + std::chrono::duration<double>(options.linger_s);
  while (Clock::now() < linger_end && !stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return code;
}

int info(const std::string& path, bool json) {
  nlohmann::json doc;
  try {
    mcap::Reader reader(path);
    std::optional<mcap::Summary> summary = reader.summary();
    std::map<uint16_t, uint64_t> counts;
    uint64_t messages = 0, start = 0, end = 0;
    std::map<uint16_t, mcap::Channel> channels_by_id;
    std::map<uint16_t, mcap::Schema> schemas_by_id;
    if (summary) {
      counts = summary->channel_message_counts;
      messages = summary->message_count;
      start = summary->message_start_time;
      end = summary->message_end_time;
      channels_by_id = summary->channels;
      schemas_by_id = summary->schemas;
      doc["chunks"] = summary->chunk_count;
      doc["compression"] = summary->compressions;
    } else {  // not closed: count by reading it all
      mcap::Message m;
      while (reader.next(m)) {
        ++counts[m.channel_id];
        start = messages++ ? std::min(start, m.log_time) : m.log_time;
        end = std::max(end, m.log_time);
      }
      channels_by_id = reader.channels();
      schemas_by_id = reader.schemas();
      doc["truncated"] = reader.truncated();
    }
    doc["file"] = path;
    doc["library"] = reader.library();
    doc["indexed"] = summary.has_value();
    doc["messages"] = messages;
    doc["duration_s"] = messages ? double(end - start) * 1e-9 : 0.0;
    doc["start_ns"] = start;
    for (const auto& [id, ch] : channels_by_id) {
      const auto schema = schemas_by_id.find(ch.schema_id);
      doc["channels"].push_back({{"id", id},
                                 {"topic", ch.topic},
                                 {"schema", schema == schemas_by_id.end() ? "" : schema->second.name},
                                 {"encoding", ch.message_encoding},
                                 {"messages", counts.count(id) ? counts[id] : 0},
                                 {"metadata", ch.metadata}});
    }
  } catch (const mcap::Error& e) {
    std::fprintf(stderr, "swapctl info: %s\n", e.what());
    return 2;
  }
  if (json) {
    std::printf("%s\n", doc.dump(1).c_str());
    return 0;
  }
  std::printf("%s: %llu messages over %.1f s, written by %s\n", path.c_str(),
              static_cast<unsigned long long>(doc["messages"].get<uint64_t>()), doc["duration_s"].get<double>(),
              doc["library"].get<std::string>().c_str());
  if (doc["indexed"].get<bool>())
    std::printf("indexed: %u chunks (%s)\n", doc["chunks"].get<unsigned>(),
                doc["compression"].empty() ? "none" : doc["compression"][0].get<std::string>().c_str());
  else
    std::printf("no summary: %s; counted by reading\n",
                doc["truncated"].get<std::string>().empty() ? "not indexed" : doc["truncated"].get<std::string>().c_str());
  std::printf("%4s  %-26s %-40s %9s  %s\n", "id", "topic", "schema", "messages", "qos");
  for (const auto& c : doc["channels"]) {
    const auto& md = c["metadata"];
    const std::string qos = md.contains("reliability") ? md["reliability"].get<std::string>() + ", " +
                                                             md["durability"].get<std::string>() + ", " +
                                                             md["history"].get<std::string>()
                                                       : "";
    std::printf("%4d  %-26s %-40s %9llu  %s\n", c["id"].get<int>(), c["topic"].get<std::string>().c_str(),
                c["schema"].get<std::string>().c_str(), static_cast<unsigned long long>(c["messages"].get<uint64_t>()),
                qos.c_str());
  }
  return 0;
}

}  // namespace swap::recording
