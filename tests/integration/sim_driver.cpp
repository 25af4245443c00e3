// swap_sim_driver: a second process for the simulator's integration test. It listens to the
// clock, the clouds and the vehicle state, commands one path, and exits 0 once the vehicle
// reports arrival at the goal with the clock advancing and well-formed segmented clouds seen.
//
//   swap_sim_driver --goal X,Y,Z [--timeout S]

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/cli.hpp"
#include "dds/endpoints.hpp"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/simPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap {
namespace {

using namespace std::chrono_literals;

int run(double gx, double gy, double gz, double timeout_s) {
  dds::ParticipantOptions options;
  options.name = "swap_sim_driver";
  dds::Participant participant(options);
  std::mutex mutex;
  uint64_t first_clock = 0, last_clock = 0, clouds = 0, semantic_points = 0, points = 0;
  std::set<uint16_t> semantics;
  std::optional<msgs::vehicle::VehicleState> state;
  dds::Reader<msgs::sim::ClockPubSubType> clock(participant, dds::topics::kClock,
                                          [&](const msgs::sim::Clock& c, const dds::fdds::SampleInfo&) {
                                            std::lock_guard<std::mutex> l(mutex);
                                            if (!first_clock) first_clock = c.time_ns();
                                            last_clock = std::max(last_clock, c.time_ns());
                                          });
  dds::Reader<msgs::sensor::SegmentedCloudPubSubType> cloud(
      participant, dds::topics::kCloud, [&](const msgs::sensor::SegmentedCloud& c, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> l(mutex);
        ++clouds;
        points = c.xyz().size() / 3;
        for (auto id : c.semantic())
          if (id) {
            ++semantic_points;
            semantics.insert(id);
          }
      });
  dds::Reader<msgs::vehicle::VehicleStatePubSubType> vehicle_state(
      participant, dds::topics::kVehicleState, [&](const msgs::vehicle::VehicleState& s, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> l(mutex);
        state = s;
      });
  dds::Writer<msgs::vehicle::PathCommandPubSubType> command(participant, dds::topics::kVehicleCommand);
  if (!command.waitForReaders(1, std::chrono::milliseconds(static_cast<int>(timeout_s * 1000)))) {
    std::printf("no simulator subscribed to path commands\n");
    return 1;
  }
  while (true) {
    std::lock_guard<std::mutex> l(mutex);
    if (state) break;
  }
  msgs::vehicle::PathCommand cmd;
  cmd.header().frame_id("world");
  cmd.header().seq(1);
  cmd.path_id(42);
  cmd.mode(msgs::vehicle::PATH_REPLACE);
  msgs::vehicle::Waypoint goal;
  goal.x(gx);
  goal.y(gy);
  goal.z(gz);
  goal.yaw(0.5);
  cmd.waypoints().push_back(goal);
  command.write(cmd);
  command.waitForAcknowledgments(5s);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
    std::lock_guard<std::mutex> l(mutex);
    if (!state || state->path_id() != 42 || state->path_status() != msgs::vehicle::PATH_ARRIVED) continue;
    const auto& p = state->pose().position();
    const double error = std::hypot(std::hypot(p.x() - gx, p.y() - gy), p.z() - gz);
    std::printf("arrived: position error %.3f m, sim time %.2f s, %llu clouds of %llu points, %zu semantics seen, "
                "collisions %u\n",
                error, (last_clock - first_clock) * 1e-9, static_cast<unsigned long long>(clouds),
                static_cast<unsigned long long>(points), semantics.size(), state->collisions());
    const bool ok = error < 0.1 && last_clock > first_clock && clouds > 0 && points > 0 && !semantics.empty() &&
                    state->collisions() == 0;
    std::printf("%s\n", ok ? "OK" : "FAILED");
    return ok ? 0 : 1;
  }
  std::printf("timeout: the vehicle did not arrive\n");
  return 1;
}

}  // namespace
}  // namespace swap

int main(int argc, char** argv) {
  CLI::App app("swap_sim_driver: commands one path to swap_sim and checks clock, clouds and arrival", "swap_sim_driver");
  std::vector<double> goal;
  double timeout_s = 60;
  app.add_option("--goal", goal, "X,Y,Z of the path's end")->required()->delimiter(',')->expected(3);
  app.add_option("--timeout", timeout_s, "[s] give up after this long")->check(swap::core::positiveNumber());
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  return swap::run(goal[0], goal[1], goal[2], timeout_s);
}
