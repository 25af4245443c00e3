// swap_bench_dds: one-way latency between two processes over swap's DDS setup, and loss of a
// 10 Hz stream of 1 MB samples on a reliable topic. Prints one JSON object on stdout.
//
//   swap_bench_dds [--samples N] [--stream-seconds S] [--no-compare] [--secure]
//
// The parent process is the receiver; it starts a copy of itself as the publisher. Both stamp
// with CLOCK_MONOTONIC (std::chrono::steady_clock), which is shared by processes on one host.
// The same measurement is repeated with Fast DDS's built-in default transports (512 KiB
// shared-memory segment) for comparison, unless --no-compare. With --secure the comparison is
// swap's profile with DDS-Security off vs on (authentication, access control, AES-GCM payloads),
// with the identities `mapping` (publisher) and `planner` (receiver) of the PKI in $SWAP_PKI_DIR
// (`tools/swap bench dds --secure` makes a throwaway one).

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_support.hpp"
#include "dds/endpoints.hpp"
#include "swap_msgs/mapPubSubTypes.h"

extern char** environ;

using namespace std::chrono_literals;

namespace swap {
namespace {

using Snapshot = mapping::MapSnapshot;
using SnapshotType = mapping::MapSnapshotPubSubType;

constexpr dds::TopicSpec kBenchTopic{"swap/bench/latency", "reliable_queue"};
// Under DDS-Security only topics of the access table exist: the map snapshot topic, whose type
// the benchmark uses, between identities allowed to write and read it.
constexpr dds::TopicSpec kSecureBenchTopic{"swap/map/snapshot", "reliable_queue"};
constexpr uint64_t kEndPhase = 99;
const std::vector<size_t> kSizes = {1024, 64 * 1024, 1024 * 1024};

uint64_t monotonicNs() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::steady_clock::now().time_since_epoch())
                                   .count());
}

struct Options {
  int samples = 200;
  double stream_seconds = 60;
  bool compare = true;
  bool library_defaults = false;  // publisher/receiver participant: Fast DDS built-in transports
  bool secure = false;            // DDS-Security on (identities mapping -> planner)
};

const dds::TopicSpec& benchTopic(const Options& o) { return o.secure ? kSecureBenchTopic : kBenchTopic; }

dds::ParticipantOptions participantOptions(const std::string& name, bool library_defaults,
                                          const std::string& identity) {
  dds::ParticipantOptions o;
  o.name = name;
  o.identity = identity;
  if (library_defaults) {
    o.profile = "fastdds_builtin_defaults";
    o.pid_participant_id = false;  // the library's ids: its 4 initial-peer ports must reach them
  }
  return o;
}

int runPublisher(const Options& options) {
  dds::Participant participant(participantOptions("bench_publisher", options.library_defaults, "mapping"));
  dds::Writer<SnapshotType> writer(participant, benchTopic(options));
  if (!writer.waitForReaders(1, 30s)) {
    std::fprintf(stderr, "publisher: no reader\n");
    return 1;
  }
  std::this_thread::sleep_for(300ms);
  Snapshot sample;
  uint64_t seq = 0;
  auto send = [&](uint64_t phase, size_t bytes) {
    sample.octree().resize(bytes);
    sample.seq(phase);
    sample.header().seq(++seq);
    sample.header().stamp_ns(monotonicNs());
    return writer.write(sample);
  };
  for (size_t phase = 0; phase < kSizes.size(); ++phase) {
    for (int i = 0; i < options.samples; ++i) {
      send(phase, kSizes[phase]);
      std::this_thread::sleep_for(10ms);  // paced: latency, not queueing
    }
  }
  uint64_t stream_sent = 0;
  const auto stream_samples = static_cast<int>(options.stream_seconds * 10);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < stream_samples; ++i) {
    if (send(kSizes.size(), kSizes.back())) ++stream_sent;
    next += 100ms;
    std::this_thread::sleep_until(next);
  }
  sample.stats().integrated_scans(stream_sent);
  send(kEndPhase, 0);
  writer.waitForAcknowledgments(10s);
  std::this_thread::sleep_for(200ms);
  return 0;
}

struct PhaseStats {
  std::vector<double> latency_ms;
};

double percentile(const std::vector<double>& v, double p) { return v.empty() ? -1 : bench::quantile(v, p); }

std::string runReceiver(const char* self, const Options& options) {
  std::mutex mutex;
  std::map<uint64_t, PhaseStats> phases;
  std::atomic<bool> done{false};
  uint64_t stream_sent = 0;
  dds::Participant participant(participantOptions("bench_receiver", options.library_defaults, "planner"));
  dds::Reader<SnapshotType> reader(participant, benchTopic(options), [&](const Snapshot& s, const dds::fdds::SampleInfo&) {
    const double ms = static_cast<double>(monotonicNs() - s.header().stamp_ns()) * 1e-6;
    std::lock_guard<std::mutex> lock(mutex);
    if (s.seq() == kEndPhase) {
      stream_sent = s.stats().integrated_scans();
      done = true;
    } else {
      phases[s.seq()].latency_ms.push_back(ms);
    }
  });

  std::vector<std::string> args = {self, "--role", "publisher", "--samples", std::to_string(options.samples),
                                   "--stream-seconds", std::to_string(options.stream_seconds)};
  if (options.library_defaults) args.push_back("--library-defaults");
  if (options.secure) args.push_back("--secure");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  if (posix_spawn(&child, self, nullptr, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "cannot start publisher\n");
    std::exit(1);
  }
  const double expected_s = 30 + options.samples * 0.012 * 3 + options.stream_seconds * 1.2;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(expected_s);
  while (!done && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(50ms);
  int status = 0;
  waitpid(child, &status, 0);

  std::lock_guard<std::mutex> lock(mutex);
  std::string json = "{\"sizes\": [";
  for (size_t phase = 0; phase < kSizes.size(); ++phase) {
    const auto& v = phases[phase].latency_ms;
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "%s{\"size_bytes\": %zu, \"samples\": %zu, \"median_ms\": %.4f, \"p99_ms\": %.4f}",
                  phase ? ", " : "", kSizes[phase], v.size(), percentile(v, 0.5), percentile(v, 0.99));
    json += buf;
  }
  const auto& stream = phases[kSizes.size()].latency_ms;
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "], \"stream_1mb_10hz\": {\"duration_s\": %.0f, \"sent\": %llu, \"received\": %zu, \"lost\": %lld, "
                "\"median_ms\": %.4f, \"p99_ms\": %.4f}, \"completed\": %s}",
                options.stream_seconds, static_cast<unsigned long long>(stream_sent), stream.size(),
                static_cast<long long>(stream_sent) - static_cast<long long>(stream.size()), percentile(stream, 0.5),
                percentile(stream, 0.99), done ? "true" : "false");
  json += buf;
  return json;
}

}  // namespace
}  // namespace swap

int main(int argc, char** argv) {
  swap::Options options;
  bool publisher = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&] {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    if (arg == "--role") publisher = next() == "publisher";
    else if (arg == "--samples") options.samples = std::max(10, std::atoi(next().c_str()));
    else if (arg == "--stream-seconds") options.stream_seconds = std::max(0.0, std::atof(next().c_str()));
    else if (arg == "--no-compare") options.compare = false;
    else if (arg == "--library-defaults") options.library_defaults = true;
    else if (arg == "--secure") options.secure = true;
    else if (arg == "--json") continue;
    else {
      std::fprintf(stderr, "usage: swap_bench_dds [--samples N] [--stream-seconds S] [--no-compare] [--secure] [--json]\n");
      return 2;
    }
  }
  // The publisher child inherits SWAP_SECURITY from the receiver, which sets it per run.
  if (publisher) return swap::runPublisher(options);
  if (!std::getenv("SWAP_DOMAIN_ID")) setenv("SWAP_DOMAIN_ID", std::to_string(201 + getpid() % 30).c_str(), 1);
  unsetenv("SWAP_IDENTITY");  // each side takes its own identity
  const bool secure = options.secure;
  options.secure = false;
  setenv("SWAP_SECURITY", "off", 1);

  std::fprintf(stderr, "swap profile: %d samples per size, then %.0f s of 1 MB at 10 Hz\n", options.samples,
               options.stream_seconds);
  const auto swap_json = swap::runReceiver(argv[0], options);
  std::string out = "{\"bench\": \"dds\", \"transport\": \"swap_participant (shm 32 MiB + udp)\", \"swap\": " + swap_json;
  if (secure) {
    if (!std::getenv("SWAP_PKI_DIR")) {
      std::fprintf(stderr, "swap_bench_dds: --secure needs SWAP_PKI_DIR (a PKI with the identities mapping and planner)\n");
      return 2;
    }
    std::fprintf(stderr, "swap profile with DDS-Security, same samples and stream\n");
    setenv("SWAP_SECURITY", "on", 1);
    swap::Options with_security = options;
    with_security.secure = true;
    out += ", \"swap_secure\": " + swap::runReceiver(argv[0], with_security);
    setenv("SWAP_SECURITY", "off", 1);
  } else if (options.compare) {
    std::fprintf(stderr, "Fast DDS built-in defaults, same samples (stream skipped)\n");
    swap::Options stock = options;
    stock.library_defaults = true;
    stock.stream_seconds = 0;
    out += ", \"fastdds_builtin_defaults\": " + swap::runReceiver(argv[0], stock);
  }
  out += ", \"target_1mb_median_ms\": 1.0}";
  std::printf("%s\n", out.c_str());
  return 0;
}
