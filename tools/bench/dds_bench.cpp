// swap_bench_dds: one-way latency between two processes over swap's DDS setup, and loss of a
// 10 Hz stream of 1 MB samples on a reliable topic. Prints one JSON object on stdout.
//
//   swap_bench_dds [--samples N] [--stream-seconds S] [--no-compare] [--secure] [--json]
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
#include "dds/validation.hpp"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/wire_check.hpp"

extern char** environ;

using namespace std::chrono_literals;

namespace swap {
namespace {

using Snapshot = msgs::mapping::MapSnapshot;
using SnapshotType = msgs::mapping::MapSnapshotPubSubType;

constexpr dds::Topic<SnapshotType> kBenchTopic{"swap/bench/latency", "reliable_queue"};
// Under DDS-Security only topics of the access table exist: the map snapshot topic, whose type
// the benchmark uses, between identities allowed to write and read it.
constexpr dds::Topic<SnapshotType> kSecureBenchTopic{"swap/map/snapshot", "reliable_queue"};
constexpr uint64_t kEndPhase = 99;
const std::vector<size_t> kSizes = {1024, 64 * 1024, 1024 * 1024};

/// A snapshot every receiver accepts (resolution and bounds in range), its octree sized per phase.
Snapshot validSample() {
  Snapshot s;
  s.resolution(0.2);
  s.bounds_min().x(-20), s.bounds_min().y(-20), s.bounds_min().z(0);
  s.bounds_max().x(20), s.bounds_max().y(20), s.bounds_max().z(10);
  return s;
}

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

const dds::Topic<SnapshotType>& benchTopic(const Options& o) { return o.secure ? kSecureBenchTopic : kBenchTopic; }

dds::ParticipantOptions participantOptions(const std::string& name, bool library_defaults,
                                          const std::string& identity) {
  dds::ParticipantOptions o;
  o.name = name;
  o.identity = identity;
  if (library_defaults) {
    o.profile = "fastdds_builtin_defaults";
    o.participant_id = -1;  // the library's ids: its 4 initial-peer ports must reach them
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
  Snapshot sample = validSample();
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

/// What every receiver checks on arrival (dds/validation.hpp) of one 1 MB sample, timed alone:
/// the wire check of its bytes and the checks of the decoded message [us, median of 200].
double validationMicros(size_t bytes) {
  Snapshot sample = validSample();
  sample.octree().resize(bytes);
  SnapshotType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  type.serialize(&sample, &payload);
  std::vector<double> us;
  for (int i = 0; i < 200; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = msgs::wireError<Snapshot>(payload.data, payload.length).empty() && dds::invalid(sample).empty();
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (!ok) throw std::logic_error("the benchmark's sample is not a valid snapshot");
  }
  return bench::quantile(us, 0.5);
}

struct PhaseStats {
  std::vector<double> latency_ms;
};

double percentile(const std::vector<double>& v, double p) { return v.empty() ? -1 : bench::quantile(v, p); }

bench::Json runReceiver(const char* self, const Options& options) {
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
  // Numbers as printed before: latencies to 4 decimals, the stream's duration in whole seconds.
  using bench::rounded;
  bench::Json json;
  bench::Json sizes = bench::Json::array();
  for (size_t phase = 0; phase < kSizes.size(); ++phase) {
    const auto& v = phases[phase].latency_ms;
    bench::Json row;
    row["size_bytes"] = kSizes[phase];
    row["samples"] = v.size();
    row["median_ms"] = rounded(percentile(v, 0.5), 4);
    row["p99_ms"] = rounded(percentile(v, 0.99), 4);
    sizes.push_back(std::move(row));
  }
  json["sizes"] = std::move(sizes);
  const auto& stream = phases[kSizes.size()].latency_ms;
  bench::Json& s = json["stream_1mb_10hz"];
  s["duration_s"] = rounded(options.stream_seconds, 0);
  s["sent"] = static_cast<unsigned long long>(stream_sent);
  s["received"] = stream.size();
  s["lost"] = static_cast<long long>(stream_sent) - static_cast<long long>(stream.size());
  s["median_ms"] = rounded(percentile(stream, 0.5), 4);
  s["p99_ms"] = rounded(percentile(stream, 0.99), 4);
  json["completed"] = done.load();
  return json;
}

}  // namespace
}  // namespace swap

int main(int argc, char** argv) {
  swap::Options options;
  std::string role = "receiver";
  bool no_compare = false;
  CLI::App app{"DDS benchmark: one-way latency between two processes and loss of a 10 Hz stream of 1 MB samples."};
  swap::bench::addCommonOptions(app);
  app.add_option("--samples", options.samples, "samples per size (1 KB, 64 KB, 1 MB)")->check(swap::bench::atLeast(10));
  app.add_option("--stream-seconds", options.stream_seconds, "duration of the 1 MB 10 Hz stream [s]")
      ->check(swap::bench::atLeast(0.0));
  app.add_flag("--no-compare", no_compare, "skip the run with Fast DDS's built-in default transports");
  app.add_flag("--secure", options.secure,
               "compare swap's profile with DDS-Security off and on (needs SWAP_PKI_DIR with the identities "
               "mapping and planner)");
  app.add_flag("--library-defaults", options.library_defaults,
               "participants with Fast DDS's built-in transports (set by the receiver for its publisher)");
  app.add_option("--role", role, "receiver, or publisher (the copy the receiver starts)")
      ->check(CLI::IsMember({"receiver", "publisher"}));
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  options.compare = !no_compare;
  const bool publisher = role == "publisher";
  // The publisher child inherits SWAP_SECURITY from the receiver, which sets it per run.
  if (publisher) return swap::runPublisher(options);
  if (!std::getenv("SWAP_DOMAIN_ID")) setenv("SWAP_DOMAIN_ID", std::to_string(201 + getpid() % 30).c_str(), 1);
  unsetenv("SWAP_IDENTITY");  // each side takes its own identity
  const bool secure = options.secure;
  options.secure = false;
  setenv("SWAP_SECURITY", "off", 1);

  std::fprintf(stderr, "swap profile: %d samples per size, then %.0f s of 1 MB at 10 Hz\n", options.samples,
               options.stream_seconds);
  swap::bench::Json out;
  out["bench"] = "dds";
  out["transport"] = "swap_participant (shm 32 MiB + udp)";
  out["swap"] = swap::runReceiver(argv[0], options);
  if (secure) {
    if (!std::getenv("SWAP_PKI_DIR")) {
      std::fprintf(stderr, "swap_bench_dds: --secure needs SWAP_PKI_DIR (a PKI with the identities mapping and planner)\n");
      return 2;
    }
    std::fprintf(stderr, "swap profile with DDS-Security, same samples and stream\n");
    setenv("SWAP_SECURITY", "on", 1);
    swap::Options with_security = options;
    with_security.secure = true;
    out["swap_secure"] = swap::runReceiver(argv[0], with_security);
    setenv("SWAP_SECURITY", "off", 1);
  } else if (options.compare) {
    std::fprintf(stderr, "Fast DDS built-in defaults, same samples (stream skipped)\n");
    swap::Options stock = options;
    stock.library_defaults = true;
    stock.stream_seconds = 0;
    out["fastdds_builtin_defaults"] = swap::runReceiver(argv[0], stock);
  }
  out["target_1mb_median_ms"] = 1.0;
  // The receipt checks' share of the 1 MB latency (issue: at most 2 %).
  const double check_us = swap::validationMicros(1024 * 1024);
  const double median_ms = out["swap"]["sizes"][2]["median_ms"].get<double>();
  out["validation_1mb_us"] = swap::bench::rounded(check_us, 2);
  out["validation_share_of_1mb_median_percent"] = swap::bench::rounded(100 * check_us / (median_ms * 1000), 2);
  swap::bench::printJson(out);
  return 0;
}
