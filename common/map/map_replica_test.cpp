#include "map/map_replica.hpp"

#include "map/map_codec.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <thread>

namespace swap::map {
namespace {

swap::msgs::mapping::MapSnapshot snapshotOf(const octomap::OcTree& tree, uint64_t seq) {
  swap::msgs::mapping::MapSnapshot s;
  s.seq(seq);
  s.resolution(tree.getResolution());
  s.octree(serializeTree(tree));
  s.bounds_max().x(10);
  s.bounds_max().y(10);
  s.bounds_max().z(5);
  return s;
}

swap::msgs::mapping::MapUpdate updateOf(uint64_t seq, const std::vector<std::pair<octomap::OcTreeKey, float>>& voxels) {
  swap::msgs::mapping::MapUpdate u;
  u.seq(seq);
  u.resolution(0.2);
  for (const auto& [key, value] : voxels) {
    u.keys().push_back(packKey(key));
    u.log_odds().push_back(value);
  }
  return u;
}

class MapReplicaTest : public ::testing::Test {
 protected:
  MapReplicaTest() : source(0.2) {
    source.updateNode(octomap::point3d(1, 1, 1), true);
    source.updateNode(octomap::point3d(2, 1, 1), false);
  }
  octomap::OcTreeKey key(double x, double y, double z) { return source.coordToKey(x, y, z); }
  octomap::OcTree source;
  MapReplica replica;
};

TEST(MapKeys, PackRoundTrip) {
  const octomap::OcTreeKey k(1, 65535, 32768);
  const auto back = unpackKey(packKey(k));
  EXPECT_EQ(back, k);
}

TEST_F(MapReplicaTest, NotReadyBeforeSnapshot) {
  EXPECT_FALSE(replica.ready());
  EXPECT_EQ(replica.state(core::Vec3(1, 1, 1)), VoxelClass::kUnknown);
  EXPECT_EQ(replica.lockedTree(), nullptr);
}

TEST_F(MapReplicaTest, SnapshotGivesSameStates) {
  ASSERT_EQ(replica.applySnapshot(snapshotOf(source, 5)), MapReplica::Result::kApplied);
  EXPECT_TRUE(replica.ready());
  EXPECT_EQ(replica.seq(), 5u);
  EXPECT_EQ(replica.state(core::Vec3(1, 1, 1)), VoxelClass::kOccupied);
  EXPECT_EQ(replica.state(core::Vec3(2, 1, 1)), VoxelClass::kFree);
  EXPECT_EQ(replica.state(core::Vec3(3, 3, 3)), VoxelClass::kUnknown);
  EXPECT_EQ(replica.bounds().max.x(), 10);
}

TEST_F(MapReplicaTest, UpdatesApplyInSequenceAndStaleOnesAreIgnored) {
  replica.applySnapshot(snapshotOf(source, 5));
  EXPECT_EQ(replica.applyUpdate(updateOf(6, {{key(3, 3, 3), 2.0f}})), MapReplica::Result::kApplied);
  EXPECT_EQ(replica.state(core::Vec3(3, 3, 3)), VoxelClass::kOccupied);
  EXPECT_EQ(replica.applyUpdate(updateOf(6, {{key(3, 3, 3), -2.0f}})), MapReplica::Result::kStale);
  EXPECT_EQ(replica.state(core::Vec3(3, 3, 3)), VoxelClass::kOccupied);
  EXPECT_EQ(replica.applyUpdate(updateOf(7, {{key(3, 3, 3), -2.0f}})), MapReplica::Result::kApplied);
  EXPECT_EQ(replica.state(core::Vec3(3, 3, 3)), VoxelClass::kFree);
  EXPECT_EQ(replica.applyUpdate(updateOf(8, {{key(1, 1, 1), NAN}})), MapReplica::Result::kRejected);
  EXPECT_EQ(replica.state(core::Vec3(1, 1, 1)), VoxelClass::kOccupied);
}

TEST_F(MapReplicaTest, GapIsBufferedAndClosedLater) {
  replica.applySnapshot(snapshotOf(source, 5));
  EXPECT_EQ(replica.applyUpdate(updateOf(7, {{key(4, 4, 4), 1.0f}})), MapReplica::Result::kBuffered);
  EXPECT_EQ(replica.state(core::Vec3(4, 4, 4)), VoxelClass::kUnknown);
  EXPECT_EQ(replica.applyUpdate(updateOf(6, {{key(3, 3, 3), 1.0f}})), MapReplica::Result::kApplied);
  EXPECT_EQ(replica.seq(), 7u);
  EXPECT_EQ(replica.state(core::Vec3(4, 4, 4)), VoxelClass::kOccupied);
}

TEST_F(MapReplicaTest, LateJoinerResynchronisesAtSnapshot) {
  // Updates before any snapshot are held; the snapshot at seq 6 makes update 6 stale and 7 apply.
  EXPECT_EQ(replica.applyUpdate(updateOf(6, {{key(3, 3, 3), 1.0f}})), MapReplica::Result::kBuffered);
  EXPECT_EQ(replica.applyUpdate(updateOf(7, {{key(4, 4, 4), 1.0f}})), MapReplica::Result::kBuffered);
  source.updateNode(key(3, 3, 3), 1.0f);
  EXPECT_EQ(replica.applySnapshot(snapshotOf(source, 6)), MapReplica::Result::kApplied);
  EXPECT_EQ(replica.seq(), 7u);
  EXPECT_EQ(replica.state(core::Vec3(4, 4, 4)), VoxelClass::kOccupied);
  EXPECT_EQ(replica.applySnapshot(snapshotOf(source, 6)), MapReplica::Result::kStale);
}

// An update refreshes only the inner nodes above its voxels: every node must hold what a refresh
// of the whole tree gives, for updates in Morton order (mapping's) or not, into pruned space too.
TEST_F(MapReplicaTest, UpdatesLeaveEveryInnerNodeAsAFullRefreshWould) {
  for (double x = 4; x < 6.4; x += 0.1)  // a pruned free block: updates inside expand it
    for (double y = 4; y < 6.4; y += 0.1)
      for (double z = 0; z < 1.6; z += 0.1) source.updateNode(octomap::point3d(x, y, z), false);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.05, 7.95);
  for (int i = 0; i < 3000; ++i) source.updateNode(octomap::point3d(u(rng), u(rng), u(rng) / 4), i % 3 == 0);
  ASSERT_EQ(replica.applySnapshot(snapshotOf(source, 5)), MapReplica::Result::kApplied);
  const auto reference = deserializeTree(serializeTree(source));
  std::uniform_real_distribution<float> value(-2.0f, 3.5f);
  for (uint64_t seq = 6; seq <= 8; ++seq) {
    std::vector<std::pair<octomap::OcTreeKey, float>> voxels;
    for (int i = 0; i < 2000; ++i) voxels.emplace_back(key(u(rng), u(rng), u(rng) / 4), value(rng));
    if (seq == 7)  // Morton order, as mapping sends them
      std::sort(voxels.begin(), voxels.end(),
                [](const auto& a, const auto& b) { return morton::encode(a.first) < morton::encode(b.first); });
    ASSERT_EQ(replica.applyUpdate(updateOf(seq, voxels)), MapReplica::Result::kApplied);
    for (const auto& [k, v] : voxels) reference->setNodeValue(k, v, true);
    reference->updateInnerOccupancy();
    replica.read([&](const octomap::OcTree& tree) {
      ASSERT_EQ(tree.size(), reference->size());
      size_t inner = 0;
      for (auto it = reference->begin_tree(), end = reference->end_tree(); it != end; ++it) {
        // (search at depth 0 would mean the full depth)
        const auto* node = it.getDepth() == 0 ? tree.getRoot() : tree.search(it.getKey(), it.getDepth());
        ASSERT_NE(node, nullptr);
        ASSERT_EQ(node->getLogOdds(), it->getLogOdds()) << "depth " << it.getDepth() << ", update " << seq;
        inner += it.isLeaf() ? 0 : 1;
      }
      EXPECT_GT(inner, 1000u);
    });
  }
}

TEST_F(MapReplicaTest, MalformedInputIsRejectedWithoutChangingTheMap) {
  replica.applySnapshot(snapshotOf(source, 5));
  auto bad = updateOf(6, {{key(3, 3, 3), 1.0f}});
  bad.log_odds().clear();
  std::string why;
  EXPECT_EQ(replica.applyUpdate(bad, &why), MapReplica::Result::kRejected);
  EXPECT_NE(why.find("keys"), std::string::npos);
  auto corrupt = snapshotOf(source, 9);
  corrupt.octree().resize(corrupt.octree().size() / 3);
  EXPECT_EQ(replica.applySnapshot(corrupt, &why), MapReplica::Result::kRejected);
  auto garbage = snapshotOf(source, 9);
  garbage.octree().assign(100, 0x42);
  EXPECT_EQ(replica.applySnapshot(garbage, &why), MapReplica::Result::kRejected);
  auto wrong_res = updateOf(6, {{key(3, 3, 3), 1.0f}});
  wrong_res.resolution(0.3);
  EXPECT_EQ(replica.applyUpdate(wrong_res, &why), MapReplica::Result::kRejected);
  EXPECT_EQ(replica.seq(), 5u);
  EXPECT_EQ(replica.state(core::Vec3(1, 1, 1)), VoxelClass::kOccupied);
  EXPECT_EQ(replica.state(core::Vec3(3, 3, 3)), VoxelClass::kUnknown);
}

// A crafted snapshot that OctoMap's own reader would follow 200,000 levels deep (stack overflow):
// the map codec checks the node stream first, so a remote sample cannot crash a replica.
TEST_F(MapReplicaTest, CraftedDeepSnapshotIsRejected) {
  replica.applySnapshot(snapshotOf(source, 5));
  auto deep = snapshotOf(source, 9);
  const std::string header = "# Octomap OcTree file\nid OcTree\nsize 200000\nres 0.2\ndata\n";
  deep.octree().assign(header.begin(), header.end());
  for (int level = 0; level < 200000; ++level) {
    const float log_odds = 0.0f;
    const auto* bytes = reinterpret_cast<const uint8_t*>(&log_odds);
    deep.octree().insert(deep.octree().end(), bytes, bytes + sizeof(log_odds));
    deep.octree().push_back(0x01);  // one child, again and again
  }
  std::string why;
  EXPECT_EQ(replica.applySnapshot(deep, &why), MapReplica::Result::kRejected);
  EXPECT_NE(why.find("below the finest level"), std::string::npos) << "rejected for: " << why;
  EXPECT_EQ(replica.seq(), 5u);
  EXPECT_EQ(replica.state(core::Vec3(1, 1, 1)), VoxelClass::kOccupied);
}

TEST_F(MapReplicaTest, RayCastsAndBoxCounts) {
  octomap::OcTree room(0.2);
  for (double x = 0.1; x < 4; x += 0.2) room.updateNode(octomap::point3d(x, 1.1, 1.1), false);
  room.updateNode(octomap::point3d(4.1, 1.1, 1.1), true);
  replica.applySnapshot(snapshotOf(room, 1));
  const auto hit = replica.castRay(core::Vec3(0.1, 1.1, 1.1), core::Vec3(1, 0, 0), 10);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->x(), 4.1, 0.11);
  bool unknown = false;
  EXPECT_FALSE(replica.castRay(core::Vec3(0.1, 1.1, 1.1), core::Vec3(-1, 0, 0), 10, &unknown).has_value());
  EXPECT_TRUE(unknown);
  EXPECT_FALSE(replica.castRay(core::Vec3(NAN, 0, 0), core::Vec3(1, 0, 0), 10).has_value());
  const auto counts = replica.countInBox({core::Vec3(0, 1.0, 1.0), core::Vec3(4.2, 1.2, 1.2)});
  EXPECT_EQ(counts.free, 20u);
  EXPECT_EQ(counts.occupied, 1u);
  EXPECT_EQ(counts.unknown, 0u);
}

TEST_F(MapReplicaTest, LockedTreeIsTheReplicaItselfAndHoldsUpdatesBack) {
  EXPECT_EQ(replica.lockedTree(), nullptr);
  replica.applySnapshot(snapshotOf(source, 5));
  auto tree = replica.lockedTree();
  ASSERT_NE(tree, nullptr);
  EXPECT_TRUE(tree->isNodeOccupied(tree->search(key(1, 1, 1))));
  // An update from another thread waits until the pointer is released, then applies.
  std::atomic<bool> applied{false};
  std::thread writer([&] {
    replica.applyUpdate(updateOf(6, {{key(1, 1, 1), -3.0f}}));
    applied = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(applied);
  EXPECT_TRUE(tree->isNodeOccupied(tree->search(key(1, 1, 1))));
  tree.reset();
  writer.join();
  EXPECT_TRUE(applied);
  EXPECT_EQ(replica.state(core::Vec3(1, 1, 1)), VoxelClass::kFree);
}

TEST_F(MapReplicaTest, SinkSeesEveryVoxelOfEveryAppliedUpdateIncludingBufferedOnes) {
  replica.applySnapshot(snapshotOf(source, 5));
  std::vector<std::pair<octomap::OcTreeKey, bool>> seen;
  const MapReplica::VoxelSink sink = [&](const octomap::OcTreeKey& k, float, bool occupied) {
    seen.emplace_back(k, occupied);
  };
  EXPECT_EQ(replica.applyUpdate(updateOf(7, {{key(3, 1, 1), 2.0f}}), nullptr, sink), MapReplica::Result::kBuffered);
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(replica.applyUpdate(updateOf(6, {{key(1, 1, 1), -3.0f}, {key(2, 1, 1), -1.0f}}), nullptr, sink),
            MapReplica::Result::kApplied);
  ASSERT_EQ(seen.size(), 3u);  // update 6, then the buffered 7
  EXPECT_EQ(seen[0].first, key(1, 1, 1));
  EXPECT_FALSE(seen[0].second);
  EXPECT_EQ(seen[2].first, key(3, 1, 1));
  EXPECT_TRUE(seen[2].second);
  EXPECT_EQ(replica.seq(), 7u);
}

}  // namespace
}  // namespace swap::map

namespace swap::map {
namespace {

constexpr uint64_t kEpoch = 7;
uint64_t seqOf(uint64_t epoch, uint64_t revision) { return (epoch << kEpochShift) | revision; }

TEST_F(MapReplicaTest, AForgedFarFutureSequenceNumberDoesNotFreezeTheReplica) {
  // One tiny snapshot with seq 2^64 - 2 once froze every replica: it "won", and every real
  // sample after it was older. Another epoch's snapshot now always replaces the map, so the
  // next real snapshot puts the replica back on the real stream.
  ASSERT_EQ(replica.applySnapshot(snapshotOf(source, seqOf(kEpoch, 10))), MapReplica::Result::kApplied);
  octomap::OcTree empty(0.2);
  ASSERT_EQ(replica.applySnapshot(snapshotOf(empty, ~uint64_t(0) - 1)), MapReplica::Result::kApplied);
  EXPECT_EQ(replica.applyUpdate(updateOf(seqOf(kEpoch, 11), {{key(3, 3, 3), 2.0f}})), MapReplica::Result::kBuffered);
  ASSERT_EQ(replica.applySnapshot(snapshotOf(source, seqOf(kEpoch, 10))), MapReplica::Result::kApplied);
  EXPECT_EQ(replica.seq(), seqOf(kEpoch, 11)) << "the buffered real update followed the real snapshot";
  EXPECT_EQ(replica.state(core::Vec3(3, 3, 3)), VoxelClass::kOccupied);
  EXPECT_EQ(replica.applyUpdate(updateOf(seqOf(kEpoch, 12), {{key(4, 3, 3), 2.0f}})), MapReplica::Result::kApplied);
}

TEST_F(MapReplicaTest, AForgedRevisionAheadInTheSameEpochIsLeftAfterARunOfStaleSamples) {
  ASSERT_EQ(replica.applySnapshot(snapshotOf(source, seqOf(kEpoch, 10))), MapReplica::Result::kApplied);
  octomap::OcTree empty(0.2);
  ASSERT_EQ(replica.applySnapshot(snapshotOf(empty, seqOf(kEpoch, (uint64_t(1) << 40) - 1))),
            MapReplica::Result::kApplied);
  uint64_t revision = 11;
  for (int i = 0; i < MapReplica::kStaleRunToResync; ++i)
    EXPECT_EQ(replica.applyUpdate(updateOf(seqOf(kEpoch, revision++), {{key(3, 3, 3), 2.0f}})),
              MapReplica::Result::kStale);
  ASSERT_EQ(replica.applySnapshot(snapshotOf(source, seqOf(kEpoch, revision - 1))), MapReplica::Result::kApplied);
  EXPECT_EQ(replica.state(core::Vec3(1, 1, 1)), VoxelClass::kOccupied);
  EXPECT_EQ(replica.applyUpdate(updateOf(seqOf(kEpoch, revision), {{key(3, 3, 3), 2.0f}})),
            MapReplica::Result::kApplied);
}

TEST_F(MapReplicaTest, ASnapshotWhoseBoundsWouldNeedAHugeGridIsRejected) {
  // ~100 bytes with 250 m bounds made the planner allocate a 2 GB grid.
  auto s = snapshotOf(source, seqOf(kEpoch, 1));
  s.bounds_min().x(-125), s.bounds_min().y(-125), s.bounds_min().z(-125);
  s.bounds_max().x(125), s.bounds_max().y(125), s.bounds_max().z(125);
  std::string why;
  EXPECT_EQ(replica.applySnapshot(s, &why), MapReplica::Result::kRejected);
  EXPECT_NE(why.find("voxels"), std::string::npos) << why;
  EXPECT_FALSE(replica.ready());
  s.bounds_max().x(1e9);
  EXPECT_EQ(replica.applySnapshot(s, &why), MapReplica::Result::kRejected);
}

TEST_F(MapReplicaTest, ABinarySnapshotIsRefusedOnTheWire) {
  // OctoMap's binary stream makes up to 8 nodes of 2 bytes (~100x): the wire carries the full one.
  auto s = snapshotOf(source, seqOf(kEpoch, 1));
  s.octree(writeSnapshot(source, SnapshotFormat::kBinary));
  std::string why;
  EXPECT_EQ(replica.applySnapshot(s, &why), MapReplica::Result::kRejected);
  EXPECT_NE(why.find("binary"), std::string::npos) << why;
}

TEST_F(MapReplicaTest, HeldBackUpdatesAreBoundedInBytes) {
  MapReplica small({uint64_t(1) << 28, 100 * 12});  // room for 100 voxels of updates
  ASSERT_EQ(small.applySnapshot(snapshotOf(source, seqOf(kEpoch, 1))), MapReplica::Result::kApplied);
  std::vector<std::pair<octomap::OcTreeKey, float>> forty;
  for (int i = 0; i < 40; ++i) forty.push_back({key(0.2 * i, 0, 0), 1.0f});
  for (uint64_t r = 10; r < 20; ++r) EXPECT_EQ(small.applyUpdate(updateOf(seqOf(kEpoch, r), forty)), MapReplica::Result::kBuffered);
  std::vector<std::pair<octomap::OcTreeKey, float>> many(200, {key(1, 1, 1), 1.0f});
  std::string why;
  EXPECT_EQ(small.applyUpdate(updateOf(seqOf(kEpoch, 30), many), &why), MapReplica::Result::kRejected) << why;
  // The newest two (18, 19) are what is left: closing the gap to 17 applies nothing more.
  for (uint64_t r = 2; r < 18; ++r) small.applyUpdate(updateOf(seqOf(kEpoch, r), {}));
  EXPECT_EQ(small.seq(), seqOf(kEpoch, 19));
}

}  // namespace
}  // namespace swap::map
