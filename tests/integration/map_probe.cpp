// swap_map_probe: a map replica in its own process, for the mapping fault tests.
//
//   swap_map_probe replica --out FILE     keeps a MapReplica in sync over DDS; on SIGTERM writes
//                                         its tree to FILE (.bt) and exits 0
//   swap_map_probe compare A B            exit 0 if the two map files (.bt or swap container) agree
//                                         voxel for voxel (occupancy class), 1 otherwise

#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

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
  dds::Reader<mapping::MapSnapshotPubSubType> snapshots(
      participant, dds::topics::kMapSnapshot, [&](const mapping::MapSnapshot& s, const dds::fdds::SampleInfo&) {
        if (replica.applySnapshot(s) == map::MapReplica::Result::kApplied) ++applied;
      });
  dds::Reader<mapping::MapUpdatePubSubType> updates(
      participant, dds::topics::kMapUpdate, [&](const mapping::MapUpdate& u, const dds::fdds::SampleInfo&) {
        if (replica.applyUpdate(u) == map::MapReplica::Result::kApplied) ++applied;
      });
  std::printf("replica ready\n");
  std::fflush(stdout);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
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

}  // namespace
}  // namespace swap

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "replica" && argc == 4 && std::string(argv[2]) == "--out") return swap::replica(argv[3]);
    if (mode == "compare" && argc == 4) return swap::compare(argv[2], argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swap_map_probe: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: swap_map_probe replica --out FILE | compare A B\n");
  return 2;
}
