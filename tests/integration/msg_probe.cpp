// swap_msg_probe: proves every message type crosses a process boundary intact.
//
//   swap_msg_probe publish [--domain N] [--timeout S]   sends one sample of every type
//   swap_msg_probe check [--config F] [--domain N]      a swap service that receives them and
//                                                       compares each with the expected sample
//
// `check` exits 0 once every type arrived equal, 1 on a mismatch or when its timeout passes.

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "core/cli.hpp"
#include "dds/endpoints.hpp"
#include "dds/service.hpp"
#include "sample_messages.hpp"

using namespace std::chrono_literals;

namespace swap {
namespace {

// Calls f(topic, member pointer, PubSubType tag) for every message type of the set.
template <class F>
void forEachType(F&& f) {
  namespace t = dds::topics;
  f(t::kClock, &testing::SampleSet::clock, msgs::sim::ClockPubSubType{});
  f(t::kVehicleState, &testing::SampleSet::vehicle_state, msgs::vehicle::VehicleStatePubSubType{});
  f(t::kVehicleCommand, &testing::SampleSet::path_command, msgs::vehicle::PathCommandPubSubType{});
  f(t::kCloud, &testing::SampleSet::cloud, msgs::sensor::SegmentedCloudPubSubType{});
  f(t::kCamera, &testing::SampleSet::camera, msgs::sensor::CameraViewPubSubType{});
  f(t::kMapUpdate, &testing::SampleSet::map_update, msgs::mapping::MapUpdatePubSubType{});
  f(t::kMapSnapshot, &testing::SampleSet::map_snapshot, msgs::mapping::MapSnapshotPubSubType{});
  f(t::kSemanticMesh, &testing::SampleSet::mesh, msgs::semantic::SemanticMeshPubSubType{});
  f(t::kPlanRequest, &testing::SampleSet::plan_request, msgs::planner::PlanRequestPubSubType{});
  f(t::kPlanResult, &testing::SampleSet::plan_result, msgs::planner::PlanResultPubSubType{});
  f(t::kMissionCommand, &testing::SampleSet::mission_command, msgs::mission::MissionCommandPubSubType{});
  f(t::kMissionStatus, &testing::SampleSet::mission_status, msgs::mission::MissionStatusPubSubType{});
  f(t::kHealth, &testing::SampleSet::heartbeat, msgs::health::HeartbeatPubSubType{});
  f(t::kEvalMetrics, &testing::SampleSet::metrics, msgs::eval::EvalMetricsPubSubType{});
}

constexpr int kTypeCount = 14;

int publish(std::optional<int> domain, double timeout_s) {
  dds::ParticipantOptions options;
  options.name = "swap_msg_probe_publisher";
  options.domain = domain;
  const auto timeout = std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  dds::Participant participant(options);
  const auto samples = testing::makeSamples();
  std::vector<std::function<bool()>> senders;  // each returns true once acknowledged
  std::vector<std::shared_ptr<void>> keep;
  bool matched = true;
  forEachType([&](const auto& spec, auto member, auto tag) {
    using PubSub = decltype(tag);
    auto writer = std::make_shared<dds::Writer<PubSub>>(participant, spec);
    keep.push_back(writer);
    // The checker has one reader per type; the heartbeat topic also has the checker's own
    // service heartbeat reader-less writer, so one matched reader is what we wait for.
    if (!writer->waitForReaders(1, timeout)) {
      std::fprintf(stderr, "no reader matched on %s\n", std::string(spec.name).c_str());
      matched = false;
    }
    const auto& message = samples.*member;
    const bool best_effort = spec.qos == "best_effort_latest";
    senders.push_back([writer, &message, best_effort] {
      writer->write(message);
      // Best-effort samples may be dropped: the publisher repeats them until the checker stops.
      return best_effort ? false : writer->waitForAcknowledgments(2000ms);
    });
  });
  if (!matched) return 1;
  std::set<size_t> acknowledged;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    for (size_t i = 0; i < senders.size(); ++i)
      if (!acknowledged.count(i) && senders[i]()) acknowledged.insert(i);
    // Done when the checker has gone away (it stops once everything arrived).
    auto* any = static_cast<dds::Writer<msgs::sim::ClockPubSubType>*>(keep.front().get());
    if (any->matchedReaders() == 0) return 0;
    std::this_thread::sleep_for(50ms);
  }
  std::fprintf(stderr, "checker still running after %.0f s\n", timeout_s);
  return 1;
}

class Checker : public dds::Node {
 public:
  Checker(dds::Service& service, const core::Config& config)
      : service_(service),
        timeout_s_(config.getDouble("timeout_s", {1, 600})),
        expected_points_(config.getInt("expected_cloud_points", {1, 10'000'000})),
        expected_(testing::makeSamples()),
        start_(std::chrono::steady_clock::now()) {
    if (expected_points_ != testing::kCloudPoints)
      config.fail("expected_cloud_points", "this probe publishes " + std::to_string(testing::kCloudPoints));
    forEachType([&](const auto& spec, auto member, auto tag) {
      using PubSub = decltype(tag);
      const std::string name(spec.name);
      const auto& expected = expected_.*member;
      readers_.push_back(std::make_shared<dds::Reader<PubSub>>(
          service.participant(), spec,
          [this, name, &expected](const typename PubSub::type& got, const dds::fdds::SampleInfo&) {
            if constexpr (std::is_same_v<PubSub, msgs::health::HeartbeatPubSubType>)
              if (got.service() != expected.service()) return;  // a service's own heartbeat
            std::lock_guard<std::mutex> lock(mutex_);
            if (got == expected) {
              if (ok_.insert(name).second) std::printf("ok %s\n", name.c_str());
            } else if (bad_.insert(name).second) {
              std::printf("MISMATCH %s\n", name.c_str());
            }
            std::fflush(stdout);
          }));
    });
  }

  void step() override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!bad_.empty()) return service_.requestStop(1);
    if (static_cast<int>(ok_.size()) == kTypeCount) {
      std::printf("all %d message types arrived intact\n", kTypeCount);
      return service_.requestStop(0);
    }
    if (std::chrono::steady_clock::now() - start_ > std::chrono::duration<double>(timeout_s_)) {
      std::printf("timeout: %zu of %d types arrived\n", ok_.size(), kTypeCount);
      return service_.requestStop(1);
    }
  }
  std::chrono::milliseconds period() const override { return 20ms; }

 private:
  dds::Service& service_;
  double timeout_s_;
  int64_t expected_points_;
  testing::SampleSet expected_;
  std::chrono::steady_clock::time_point start_;
  std::vector<std::shared_ptr<void>> readers_;
  std::mutex mutex_;
  std::set<std::string> ok_, bad_;
};

}  // namespace
}  // namespace swap

int main(int argc, char** argv) {
  // `check` is a swap service with the service command line of every swap process.
  if (argc > 1 && std::string(argv[1]) == "check")
    return swap::dds::runService<swap::Checker>("swap_msg_probe", argc - 1, argv + 1,
                                                {"swap_msg_probe check: receives one sample of every type", {}});
  CLI::App app("swap_msg_probe: one sample of every message type across a process boundary", "swap_msg_probe");
  app.require_subcommand(1);
  std::optional<int> domain;
  double timeout_s = 30;
  auto* publish = app.add_subcommand("publish", "send one sample of every type (then: check)");
  publish->add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232));
  publish->add_option("--timeout", timeout_s, "[s] wait this long for the checker")->check(swap::core::positiveNumber());
  app.add_subcommand("check", "a swap service that checks what arrives (service options: check --help)");
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  return swap::publish(domain, timeout_s);
}
