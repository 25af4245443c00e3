// swap_map_probe: a map replica in its own process, for the mapping fault tests.
//
//   swap_map_probe replica --out FILE     keeps a MapReplica in sync over DDS; on SIGTERM writes
//                                         its tree to FILE (.bt) and exits 0
//   swap_map_probe compare A B            exit 0 if the two map files (.bt or swap container) agree
//                                         voxel for voxel (occupancy class), 1 otherwise
//   swap_map_probe contains A B           exit 0 if every voxel known in A is known in B (nothing
//                                         of A lost), 1 otherwise

#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include "core/cli.hpp"
#include "dds/endpoints.hpp"
#include "map/map_replica.hpp"
#include "map/map_codec.hpp"
#include "swap_msgs/mapPubSubTypes.h"

namespace swap {
namespace {

std::atomic<bool> g_stop{false};

int replica(const std::string& out) {
  std::signal(SIGTERM, [](int) { g_stop = true; });
  std::signal(SIGINT, [](int) { g_stop = true; });
  dds::ParticipantOptions options;
  options.name = "swap_map_probe";
  dds::Participant participant(options);
  map::MapReplica replica;
  std::atomic<uint64_t> applied{0};
  std::atomic<bool> following{false};  // an update applied: in sync with the live stream
  dds::Reader<msgs::mapping::MapSnapshotPubSubType> snapshots(
      participant, dds::topics::kMapSnapshot, [&](const msgs::mapping::MapSnapshot& s, const dds::fdds::SampleInfo&) {
        if (replica.applySnapshot(s) == map::MapReplica::Result::kApplied) ++applied;
      });
  dds::Reader<msgs::mapping::MapUpdatePubSubType> updates(
      participant, dds::topics::kMapUpdate, [&](const msgs::mapping::MapUpdate& u, const dds::fdds::SampleInfo&) {
        if (replica.applyUpdate(u) == map::MapReplica::Result::kApplied) ++applied, following = true;
      });
  std::printf("replica ready\n");
  std::fflush(stdout);
  bool announced = false, announced_following = false;
  while (!g_stop) {
    if (!announced_following && following) {  // for tests of how soon a late replica catches up
      std::printf("following updates at seq %llu\n", static_cast<unsigned long long>(replica.seq()));
      std::fflush(stdout);
      announced_following = true;
    }
    if (!announced && replica.ready()) {  // for tests that must not stop it before its first snapshot
      std::printf("snapshot received\n");
      std::fflush(stdout);
      announced = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!replica.ready()) {
    std::printf("no snapshot received\n");
    return 1;
  }
  replica.read([&](const octomap::OcTree& tree) { map::saveAtomically(tree, out); });
  std::printf("replica at seq %llu after %llu applied messages written to %s\n",
              static_cast<unsigned long long>(replica.seq()), static_cast<unsigned long long>(applied.load()),
              out.c_str());
  return 0;
}

int compare(const std::string& a, const std::string& b) {
  const auto ta = map::load(a);
  const auto tb = map::load(b);
  const auto cmp = map::compareMaps(*ta, *tb);
  std::printf("%llu known voxels, %llu agree (%.6f)\n", static_cast<unsigned long long>(cmp.unionKnown()),
              static_cast<unsigned long long>(cmp.agreeing()), cmp.agreement());
  return cmp.sameClasses() && cmp.unionKnown() > 0 ? 0 : 1;
}

int contains(const std::string& a, const std::string& b) {
  const auto ta = map::load(a);
  const auto tb = map::load(b);
  const auto cmp = map::compareMaps(*ta, *tb);
  const uint64_t known_a = cmp.counts[1][0] + cmp.counts[1][1] + cmp.counts[1][2] + cmp.counts[2][0] +
                           cmp.counts[2][1] + cmp.counts[2][2];
  const uint64_t lost = cmp.counts[1][0] + cmp.counts[2][0];
  std::printf("%llu voxels known in %s, %llu of them unknown in %s\n", static_cast<unsigned long long>(known_a),
              a.c_str(), static_cast<unsigned long long>(lost), b.c_str());
  return lost == 0 && known_a > 0 ? 0 : 1;
}

}  // namespace
}  // namespace swap

int main(int argc, char** argv) {
  CLI::App app("swap_map_probe: a map replica in its own process, and map file comparisons", "swap_map_probe");
  app.require_subcommand(1);
  std::string out, a, b;
  auto* replica = app.add_subcommand("replica", "keep a replica in sync; on SIGTERM write it to --out and exit 0");
  replica->add_option("--out", out, "map file to write (.bt)")->required();
  auto* compare = app.add_subcommand("compare", "exit 0 if A and B agree voxel for voxel (occupancy class)");
  auto* contains = app.add_subcommand("contains", "exit 0 if every voxel known in A is known in B");
  for (auto* sub : {compare, contains}) {
    sub->add_option("A", a, "map file (.bt or swap container)")->required()->check(CLI::ExistingFile);
    sub->add_option("B", b, "map file (.bt or swap container)")->required()->check(CLI::ExistingFile);
  }
  if (const auto code = swap::core::parseCommandLine(app, argc, argv)) return *code;
  try {
    if (replica->parsed()) return swap::replica(out);
    if (compare->parsed()) return swap::compare(a, b);
    return swap::contains(a, b);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swap_map_probe: %s\n", e.what());
    return 1;
  }
}
