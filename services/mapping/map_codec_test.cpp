#include "map/map_codec.hpp"

#include "mapping/integrator.hpp"
#include "mapping/synthetic_scene.hpp"

#include "core/temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace swap::mapping {
namespace {

using octomap::point3d;
using namespace swap::map;

constexpr double kRes = 0.2;

LidarModel smallLidar() {
  LidarModel l;
  l.channels = 12;
  l.points_per_channel = 180;
  l.max_range_m = 15.0;
  return l;
}

/// Integrates the synthetic scans into `tree`, returning each scan's changes.
std::vector<std::vector<ChangedVoxel>> buildMap(octomap::OcTree& tree, size_t scans) {
  auto source = SyntheticLidarSource::plantPath(scans, 11, smallLidar());
  FilterParams fp;
  fp.bounds = source->bounds();
  fp.max_range_m = 15.0;
  const CloudFilter filter(fp);
  Integrator integrator(tree, fp.bounds);
  std::vector<std::vector<ChangedVoxel>> changes;
  for (size_t i = 0; i < source->scanCount(); ++i) {
    ValidatedCloud cloud;
    filter.filter(source->scan(i), cloud);
    changes.push_back(integrator.integrate(cloud).changed);
  }
  return changes;
}

using core::TempDir;

std::vector<uint8_t> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeAll(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

TEST(MapDelta, ApplyingScanDeltasReplicatesTheMap) {
  for (const DeltaEncoding enc : {DeltaEncoding::kLogOdds, DeltaEncoding::kClass}) {
    octomap::OcTree source(kRes), replica(kRes);
    const auto changes = buildMap(source, 3);
    size_t bytes = 0;
    for (const auto& scan_changes : changes) {
      const std::vector<uint8_t> wire = encodeDelta(deltaFromChanges(scan_changes, kRes), enc);
      bytes += wire.size();
      applyDelta(replica, decodeDelta(wire));
    }
    const MapComparison cmp = compareMaps(source, replica);
    EXPECT_TRUE(cmp.sameClasses()) << "agreement " << cmp.agreement();
    EXPECT_GT(cmp.unionKnown(), 1000u);
    size_t total = 0;
    for (const auto& c : changes) total += c.size();
    // Keys are delta-varint coded: well under 8 bytes per voxel plus the value.
    EXPECT_LT(double(bytes) / double(total), enc == DeltaEncoding::kClass ? 4.0 : 7.0);
  }
}

TEST(MapDelta, BatchedApplyEqualsSequentialSetNodeValue) {
  octomap::OcTree source(kRes);
  const auto changes = buildMap(source, 2);
  octomap::OcTree batched(kRes), sequential(kRes);
  for (const auto& scan_changes : changes) {
    const MapDelta delta = deltaFromChanges(scan_changes, kRes);
    applyDelta(batched, delta);
    for (const VoxelChange& v : delta.voxels) sequential.setNodeValue(v.key, v.log_odds, false);
  }
  EXPECT_TRUE(batched == sequential);
  EXPECT_EQ(batched.size(), sequential.size());
  // Applying onto a non-empty tree with pruned regions too.
  MapDelta all;
  all.resolution = kRes;
  for (auto it = source.begin_leafs(16); it != source.end_leafs(); ++it) {
    all.voxels.push_back({it.getKey(), VoxelClass::kFree, -2.0f});
  }
  applyDelta(batched, all);
  for (const VoxelChange& v : all.voxels) sequential.setNodeValue(v.key, v.log_odds, false);
  EXPECT_TRUE(batched == sequential);
}

TEST(MapDelta, UnknownDeletesAndRoundTripsExactly) {
  MapDelta d;
  d.resolution = kRes;
  d.voxels = {{octomap::OcTreeKey(32768, 32768, 32768), VoxelClass::kOccupied, 2.5f},
              {octomap::OcTreeKey(1, 2, 3), VoxelClass::kFree, -1.25f},
              {octomap::OcTreeKey(65535, 0, 65535), VoxelClass::kUnknown, 0.0f}};
  const MapDelta back = decodeDelta(encodeDelta(d, DeltaEncoding::kLogOdds));
  ASSERT_EQ(back.voxels.size(), 3u);
  EXPECT_DOUBLE_EQ(back.resolution, kRes);
  // Decoded in Morton order: (1,2,3) has root child 0, (65535,0,65535) child 5, the centre child 7.
  EXPECT_EQ(back.voxels[0].key, octomap::OcTreeKey(1, 2, 3));
  EXPECT_EQ(back.voxels[0].log_odds, -1.25f);
  EXPECT_EQ(back.voxels[0].cls, VoxelClass::kFree);
  EXPECT_EQ(back.voxels[1].cls, VoxelClass::kUnknown);
  EXPECT_EQ(back.voxels[2].log_odds, 2.5f);
  EXPECT_EQ(back.voxels[2].cls, VoxelClass::kOccupied);

  octomap::OcTree tree(kRes);
  tree.updateNode(octomap::OcTreeKey(65535, 0, 65535), true, false);
  applyDelta(tree, back);
  EXPECT_EQ(classAt(tree, octomap::OcTreeKey(65535, 0, 65535)), VoxelClass::kUnknown);
  EXPECT_EQ(classAt(tree, octomap::OcTreeKey(32768, 32768, 32768)), VoxelClass::kOccupied);
}

TEST(MapDelta, DeleteVoxelKeepsPrunedNeighbours) {
  octomap::OcTree tree(kRes);
  const octomap::OcTreeKey base(32768, 32768, 32768);
  for (int x = 0; x < 4; ++x) {
    for (int y = 0; y < 4; ++y) {
      for (int z = 0; z < 4; ++z) tree.updateNode(octomap::OcTreeKey(base[0] + x, base[1] + y, base[2] + z), false, false);
    }
  }
  ASSERT_EQ(tree.getNumLeafNodes(), 1u);  // pruned to one node
  deleteVoxel(tree, octomap::OcTreeKey(base[0] + 1, base[1] + 2, base[2] + 3));
  EXPECT_EQ(classAt(tree, octomap::OcTreeKey(base[0] + 1, base[1] + 2, base[2] + 3)), VoxelClass::kUnknown);
  EXPECT_EQ(computeStatistics(tree, KeyBox{base, octomap::OcTreeKey(base[0] + 3, base[1] + 3, base[2] + 3)}).free_voxels,
            63u);
  // Delete everything: the tree ends empty without tripping OctoMap's assertions.
  for (int x = 0; x < 4; ++x) {
    for (int y = 0; y < 4; ++y) {
      for (int z = 0; z < 4; ++z) deleteVoxel(tree, octomap::OcTreeKey(base[0] + x, base[1] + y, base[2] + z));
    }
  }
  EXPECT_EQ(tree.getRoot(), nullptr);
  EXPECT_EQ(tree.size(), 0u);
  deleteVoxel(tree, base);  // no-op on an empty tree
}

TEST(MapDelta, RejectsCorruptInput) {
  MapDelta d;
  d.resolution = kRes;
  d.voxels = {{octomap::OcTreeKey(10, 10, 10), VoxelClass::kFree, -1.0f}};
  const std::vector<uint8_t> good = encodeDelta(d, DeltaEncoding::kLogOdds);
  EXPECT_NO_THROW(decodeDelta(good));
  std::vector<uint8_t> flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  EXPECT_THROW(decodeDelta(flipped), MapCodecError);
  EXPECT_THROW(decodeDelta(std::vector<uint8_t>(good.begin(), good.end() - 1)), MapCodecError);
  EXPECT_THROW(decodeDelta(std::vector<uint8_t>()), MapCodecError);
  octomap::OcTree other(0.3);
  EXPECT_THROW(applyDelta(other, decodeDelta(good)), MapCodecError);
  d.voxels.push_back(d.voxels[0]);
  EXPECT_THROW(encodeDelta(d, DeltaEncoding::kClass), MapCodecError);  // duplicate key
}

TEST(Snapshot, RoundTripsBothFormats) {
  octomap::OcTree tree(kRes);
  buildMap(tree, 2);
  const auto full = readSnapshot(writeSnapshot(tree, SnapshotFormat::kFull));
  EXPECT_TRUE(*full == tree);  // log-odds preserved
  const auto binary = readSnapshot(writeSnapshot(tree, SnapshotFormat::kBinary));
  EXPECT_DOUBLE_EQ(binary->getResolution(), kRes);
  EXPECT_TRUE(compareMaps(tree, *binary).sameClasses());  // classes preserved
  const octomap::OcTree empty(kRes);
  EXPECT_EQ(readSnapshot(writeSnapshot(empty, SnapshotFormat::kBinary))->size(), 0u);
  EXPECT_EQ(readSnapshot(writeSnapshot(empty, SnapshotFormat::kFull))->size(), 0u);
}

TEST(Snapshot, RejectsMalformedStreams) {
  octomap::OcTree tree(kRes);
  buildMap(tree, 1);
  for (const SnapshotFormat f : {SnapshotFormat::kBinary, SnapshotFormat::kFull}) {
    const std::vector<uint8_t> good = writeSnapshot(tree, f);
    EXPECT_THROW(readSnapshot(std::vector<uint8_t>(good.begin(), good.end() - 3)), MapCodecError);
    std::vector<uint8_t> longer = good;
    longer.push_back(0);
    EXPECT_THROW(readSnapshot(longer), MapCodecError);
    EXPECT_THROW(readSnapshot(std::vector<uint8_t>(good.begin(), good.begin() + 20)), MapCodecError);
  }
  // A binary body that claims inner nodes forever must not recurse past the finest level.
  std::string evil = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.2\ndata\n";
  evil += std::string(64, '\xff');
  EXPECT_THROW(readSnapshot(std::vector<uint8_t>(evil.begin(), evil.end())), MapCodecError);
  const std::string wrong_type = "# Octomap OcTree file\nid ColorOcTree\nres 0.2\ndata\n";
  EXPECT_THROW(readSnapshot(std::vector<uint8_t>(wrong_type.begin(), wrong_type.end())), MapCodecError);
}

TEST(Compare, CountsDisagreementsPerVoxel) {
  octomap::OcTree a(kRes), b(kRes);
  // 8x8x8 free block (pruned in a) against the same block voxel by voxel with one occupied.
  const octomap::OcTreeKey base(32768, 32768, 32768);
  for (int x = 0; x < 8; ++x) {
    for (int y = 0; y < 8; ++y) {
      for (int z = 0; z < 8; ++z) {
        const octomap::OcTreeKey k(base[0] + x, base[1] + y, base[2] + z);
        a.updateNode(k, false, false);
        b.updateNode(k, x == 3 && y == 3 && z == 3, false);
      }
    }
  }
  b.updateNode(octomap::OcTreeKey(base[0] + 40, base[1], base[2]), true, false);
  const MapComparison cmp = compareMaps(a, b);
  EXPECT_EQ(cmp.unionKnown(), 513u);
  EXPECT_EQ(cmp.counts[int(VoxelClass::kFree)][int(VoxelClass::kFree)], 511u);
  EXPECT_EQ(cmp.counts[int(VoxelClass::kFree)][int(VoxelClass::kOccupied)], 1u);
  EXPECT_EQ(cmp.counts[int(VoxelClass::kUnknown)][int(VoxelClass::kOccupied)], 1u);
  EXPECT_FALSE(cmp.sameClasses());
  const KeyBox box{base, octomap::OcTreeKey(base[0] + 2, base[1] + 7, base[2] + 7)};
  EXPECT_TRUE(compareMaps(a, b, box).sameClasses());
  EXPECT_EQ(compareMaps(a, b, box).unionKnown(), 3u * 64);
}

TEST(Persistence, AtomicSaveAndLoadAllFormats) {
  TempDir dir;
  octomap::OcTree tree(kRes);
  buildMap(tree, 2);
  for (const std::string name : {"map.swapmap", "map.ot", "map.bt"}) {
    const std::string path = dir.file(name);
    saveAtomically(tree, path);
    saveAtomically(tree, path);  // overwrite in place
    const auto loaded = load(path);
    EXPECT_TRUE(compareMaps(tree, *loaded).sameClasses()) << name;
    if (name != "map.bt") {
      EXPECT_TRUE(*loaded == tree) << name;
    }
  }
  exportBt(tree, dir.file("export.bt"));
  octomap::OcTree stock_read(0.1);
  ASSERT_TRUE(stock_read.readBinary(dir.file("export.bt")));  // plain OctoMap can read it
  EXPECT_TRUE(compareMaps(tree, stock_read).sameClasses());
  // No temp files left behind.
  EXPECT_EQ(std::system(("test -z \"$(ls " + dir.file("") + " | grep tmp)\"").c_str()), 0);
}

TEST(Persistence, CorruptFilesGiveClearErrors) {
  TempDir dir;
  octomap::OcTree tree(kRes);
  buildMap(tree, 1);
  const std::string path = dir.file("map.swapmap");
  saveAtomically(tree, path);
  const std::vector<uint8_t> good = readAll(path);

  const auto expect_error = [&](const std::vector<uint8_t>& bytes, const std::string& needle) {
    writeAll(path, bytes);
    try {
      load(path);
      ADD_FAILURE() << "expected MapCodecError containing '" << needle << "'";
    } catch (const MapCodecError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  std::vector<uint8_t> flipped = good;
  flipped[good.size() - 10] ^= 0x01;
  expect_error(flipped, "checksum");
  expect_error(std::vector<uint8_t>(good.begin(), good.end() - 100), "truncated");
  expect_error({}, "empty");
  expect_error({'h', 'e', 'l', 'l', 'o', '\n'}, "OctoMap header");
  EXPECT_THROW(load(dir.file("missing.bt")), MapCodecError);
  EXPECT_THROW(saveAtomically(tree, dir.file("no/such/dir/map.bt")), MapCodecError);
}

}  // namespace
}  // namespace swap::mapping
