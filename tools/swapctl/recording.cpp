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
#include <stdexcept>
#include <thread>

#include "dds/endpoints.hpp"
#include "dds/topics.hpp"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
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
using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

constexpr char kMagic[8] = {'S', 'W', 'A', 'P', 'R', 'E', 'C', '\n'};
constexpr uint32_t kVersion = 1;
// Larger than any sample within swap's bounds (dds/bounds.hpp: a 512 MiB map is the largest).
constexpr uint32_t kMaxRecordBytes = 600u << 20;

class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Appends records to the file; called from the middleware's listener threads.
class Sink {
 public:
  explicit Sink(const std::string& path) : out_(path, std::ios::binary | std::ios::trunc), t0_(Clock::now()) {
    if (!out_) throw std::runtime_error(path + ": cannot write");
  }
  void header(const std::vector<std::pair<std::string, std::string>>& topics) {
    out_.write(kMagic, sizeof kMagic);
    put<uint32_t>(kVersion);
    put<uint32_t>(uint32_t(topics.size()));
    for (const auto& [name, type] : topics) {
      putString(name);
      putString(type);
    }
    out_.flush();
  }
  void append(uint16_t topic, const uint8_t* data, uint32_t size) {
    const uint64_t t = uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0_).count());
    std::lock_guard<std::mutex> lock(mutex_);
    put<uint64_t>(t);
    put<uint16_t>(topic);
    put<uint32_t>(size);
    out_.write(reinterpret_cast<const char*>(data), size);
    ++samples_;
    bytes_ += size;
  }
  void flush() {
    std::lock_guard<std::mutex> lock(mutex_);
    out_.flush();
  }
  bool good() const { return bool(out_); }
  uint64_t samples() const { return samples_; }
  uint64_t bytes() const { return bytes_; }

 private:
  template <class T>
  void put(T v) {  // little-endian on every host swap builds for (x86-64, arm64)
    out_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void putString(const std::string& s) {
    put<uint16_t>(uint16_t(s.size()));
    out_.write(s.data(), std::streamsize(s.size()));
  }
  std::ofstream out_;
  Clock::time_point t0_;
  std::mutex mutex_;
  uint64_t samples_ = 0, bytes_ = 0;
};

struct AnyReader {
  virtual ~AnyReader() = default;
};
struct AnyWriter {
  virtual ~AnyWriter() = default;
  /// Decodes one recorded sample and publishes it; false if it does not decode.
  virtual bool write(const uint8_t* data, uint32_t size) = 0;
  virtual int matchedReaders() const = 0;
  virtual void waitForAcknowledgments(std::chrono::milliseconds timeout) = 0;
};

template <class PubSubType>
struct TypedReader : AnyReader {
  TypedReader(dds::Participant& p, const dds::Topic<PubSubType>& spec, uint16_t index, Sink& sink, std::atomic<bool>& done)
      : reader(p, spec, [this, index, &sink, &done](const typename PubSubType::type& m, const dds::fdds::SampleInfo&) {
          auto* sample = const_cast<typename PubSubType::type*>(&m);
          Payload payload(type.getSerializedSizeProvider(sample)());
          if (type.serialize(sample, &payload)) sink.append(index, payload.data, payload.length);
          if constexpr (std::is_same_v<PubSubType, msgs::mission::MissionStatusPubSubType>) {
            if (m.mode() == msgs::mission::MODE_DONE || m.mode() == msgs::mission::MODE_ABORTED) done = true;
          }
        }) {}
  PubSubType type;
  dds::Reader<PubSubType> reader;  // last: its callback uses `type`
};

template <class PubSubType>
struct TypedWriter : AnyWriter {
  TypedWriter(dds::Participant& p, const dds::Topic<PubSubType>& spec) : writer(p, spec) {}
  bool write(const uint8_t* data, uint32_t size) override {
    Payload payload(size);
    std::memcpy(payload.data, data, size);
    payload.length = size;
    // A recording is input from outside: hold it to what every reader holds samples to.
    dds::Received<typename PubSubType::type> message;
    type.deserialize(&payload, static_cast<typename PubSubType::type*>(&message));
    if (!message.refused.empty() || !dds::invalid(static_cast<const typename PubSubType::type&>(message)).empty())
      return false;
    return writer.write(message);
  }
  int matchedReaders() const override { return writer.matchedReaders(); }
  void waitForAcknowledgments(std::chrono::milliseconds timeout) override { writer.waitForAcknowledgments(timeout); }
  dds::SafeTypeSupport<PubSubType> type;
  dds::Writer<PubSubType> writer;
};

/// One topic of swap and its type, with typed reader and writer factories.
struct Channel {
  std::string_view name;
  std::string type_name;
  std::function<std::unique_ptr<AnyReader>(dds::Participant&, uint16_t, Sink&, std::atomic<bool>&)> reader;
  std::function<std::unique_ptr<AnyWriter>(dds::Participant&)> writer;
};

template <class PubSubType>
Channel channel(const dds::Topic<PubSubType>& spec) {
  return {spec.name, PubSubType().getName(),
          [spec](dds::Participant& p, uint16_t index, Sink& sink, std::atomic<bool>& done) {
            return std::make_unique<TypedReader<PubSubType>>(p, spec, index, sink, done);
          },
          [spec](dds::Participant& p) { return std::make_unique<TypedWriter<PubSubType>>(p, spec); }};
}

const std::vector<Channel>& channels() {
  namespace t = dds::topics;
  using namespace msgs;
  static const std::vector<Channel> all = {
      channel<sim::ClockPubSubType>(t::kClock),
      channel<vehicle::VehicleStatePubSubType>(t::kVehicleState),
      channel<vehicle::PathCommandPubSubType>(t::kVehicleCommand),
      channel<sensor::SegmentedCloudPubSubType>(t::kCloud),
      channel<sensor::CameraViewPubSubType>(t::kCamera),
      channel<mapping::MapUpdatePubSubType>(t::kMapUpdate),
      channel<sensor::SegmentedCloudPubSubType>(t::kSemanticPoints),
      channel<mapping::MapSnapshotPubSubType>(t::kMapSnapshot),
      channel<semantic::SemanticMeshPubSubType>(t::kSemanticMesh),
      channel<planner::PlanRequestPubSubType>(t::kPlanRequest),
      channel<planner::PlanResultPubSubType>(t::kPlanResult),
      channel<mission::MissionCommandPubSubType>(t::kMissionCommand),
      channel<mission::MissionStatusPubSubType>(t::kMissionStatus),
      channel<health::HeartbeatPubSubType>(t::kHealth),
      channel<eval::EvalMetricsPubSubType>(t::kEvalMetrics),
  };
  return all;
}

/// Reads a recording strictly: every error names the offset.
class Source {
 public:
  explicit Source(const std::string& path) : in_(path, std::ios::binary) {
    if (!in_) throw std::runtime_error(path + ": cannot read");
    char magic[8];
    if (!in_.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0)
      throw FormatError(path + ": not a swap recording (no SWAPREC header)");
    const uint32_t version = get<uint32_t>("version");
    if (version != kVersion)
      throw FormatError(path + ": recording version " + std::to_string(version) + ", this swapctl reads " +
                        std::to_string(kVersion));
    const uint32_t n = get<uint32_t>("topic count");
    if (n == 0 || n > 4096) throw FormatError(path + ": topic count " + std::to_string(n) + " is implausible");
    for (uint32_t i = 0; i < n; ++i) {
      std::string name = getString("topic name"), type = getString("type name");
      topics_.emplace_back(std::move(name), std::move(type));
    }
  }
  const std::vector<std::pair<std::string, std::string>>& topics() const { return topics_; }

  struct Record {
    uint64_t t_ns = 0;
    uint16_t topic = 0;
    std::vector<uint8_t> data;
  };
  /// The next whole record; false at the end (or at a record cut off there, with `truncated`).
  bool next(Record& r) {
    const auto at = in_.tellg();
    char head[14];
    if (!in_.read(head, sizeof head)) {
      truncated_ = in_.gcount() > 0;
      return false;
    }
    std::memcpy(&r.t_ns, head, 8);
    std::memcpy(&r.topic, head + 8, 2);
    uint32_t size = 0;
    std::memcpy(&size, head + 10, 4);
    if (r.topic >= topics_.size())
      throw FormatError("record at byte " + std::to_string(at) + ": topic " + std::to_string(r.topic) + " of " +
                        std::to_string(topics_.size()));
    if (size > kMaxRecordBytes)
      throw FormatError("record at byte " + std::to_string(at) + ": " + std::to_string(size) + " bytes");
    r.data.resize(size);
    if (!in_.read(reinterpret_cast<char*>(r.data.data()), size)) {
      truncated_ = true;
      return false;
    }
    return true;
  }
  bool truncated() const { return truncated_; }

 private:
  template <class T>
  T get(const char* what) {
    T v{};
    if (!in_.read(reinterpret_cast<char*>(&v), sizeof v)) throw FormatError(std::string("header cut off at the ") + what);
    return v;
  }
  std::string getString(const char* what) {
    const uint16_t n = get<uint16_t>(what);
    std::string s(n, '\0');
    if (!in_.read(s.data(), n)) throw FormatError(std::string("header cut off in a ") + what);
    return s;
  }
  std::ifstream in_;
  std::vector<std::pair<std::string, std::string>> topics_;
  bool truncated_ = false;
};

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
  Sink sink(options.path);
  std::vector<std::pair<std::string, std::string>> table;
  std::vector<const Channel*> recorded;
  for (const Channel& c : channels()) {
    if (std::find(options.exclude.begin(), options.exclude.end(), c.name) != options.exclude.end()) continue;
    table.emplace_back(std::string(c.name), c.type_name);
    recorded.push_back(&c);
  }
  sink.header(table);
  std::atomic<bool> done{false};
  std::vector<std::unique_ptr<AnyReader>> readers;
  for (size_t i = 0; i < recorded.size(); ++i) readers.push_back(recorded[i]->reader(participant, uint16_t(i), sink, done));
  std::fprintf(stderr, "swapctl record: %zu topics on domain %d into %s\n", recorded.size(), participant.domain(),
               options.path.c_str());
  const auto started = Clock::now();
  while (!stop && !(options.until_done && done)) {
    if (options.duration_s > 0 && Clock::now() - started >= std::chrono::duration<double>(options.duration_s)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  readers.clear();  // no callback runs past here
  sink.flush();
  if (!sink.good()) {
    std::fprintf(stderr, "swapctl record: writing %s failed\n", options.path.c_str());
    return 1;
  }
  std::fprintf(stderr, "swapctl record: %llu samples, %.1f MB\n", static_cast<unsigned long long>(sink.samples()),
               double(sink.bytes()) / 1e6);
  return 0;
}

int play(dds::Participant& participant, const PlayOptions& options, const volatile std::sig_atomic_t& stop) {
  try {
    Source source(options.path);
    // Writers for the recorded topics this swapctl knows, matched by topic and type name.
    std::vector<std::unique_ptr<AnyWriter>> writers;
    for (const auto& [name, type] : source.topics()) {
      const auto it = std::find_if(channels().begin(), channels().end(),
                                   [&](const Channel& c) { return c.name == name && c.type_name == type; });
      if (it == channels().end()) std::fprintf(stderr, "swapctl play: skipping unknown topic %s (%s)\n", name.c_str(), type.c_str());
      writers.push_back(it == channels().end() ? nullptr : it->writer(participant));
    }
    // Discovery: give the readers a moment to match, or volatile samples go to nobody.
    const auto discovery_end = Clock::now() + std::chrono::duration<double>(options.discovery_s);
    while (Clock::now() < discovery_end && !stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto started = Clock::now();
    Source::Record r;
    uint64_t played = 0, undecodable = 0;
    while (!stop && source.next(r)) {
      if (options.rate > 0) {
        const auto due = started + std::chrono::nanoseconds(uint64_t(double(r.t_ns) / options.rate));
        std::this_thread::sleep_until(due);
      }
      AnyWriter* w = writers[r.topic].get();
      if (!w) continue;
      if (w->write(r.data.data(), uint32_t(r.data.size()))) {
        ++played;
      } else {
        ++undecodable;
      }
    }
    // Reliable readers get the last samples before the writers go (5 s for all of them at most).
    const auto acks_end = Clock::now() + std::chrono::seconds(5);
    for (const auto& w : writers) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(acks_end - Clock::now());
      if (w && left.count() > 0) w->waitForAcknowledgments(left);
    }
    if (source.truncated()) std::fprintf(stderr, "swapctl play: the recording ends mid-record (cut off); played up to it\n");
    std::fprintf(stderr, "swapctl play: %llu samples played, %llu not decodable or beyond bounds\n",
                 static_cast<unsigned long long>(played), static_cast<unsigned long long>(undecodable));
    const auto linger_end = Clock::now() + std::chrono::duration<double>(options.linger_s);
    while (Clock::now() < linger_end && !stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return 0;
  } catch (const FormatError& e) {
    std::fprintf(stderr, "swapctl play: %s\n", e.what());
    return 2;
  }
}

}  // namespace swap::recording
