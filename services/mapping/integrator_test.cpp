#include "mapping/integrator.hpp"

#include "map/map_codec.hpp"
#include "mapping/synthetic_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

namespace swap::mapping {
namespace {

using octomap::point3d;
using namespace swap::map;

constexpr double kRes = 0.2;

Bounds wideBounds() { return Bounds{point3d(-30, -30, -10), point3d(30, 30, 20)}; }

FilterParams filterParams(const Bounds& b, double max_range) {
  FilterParams p;
  p.bounds = b;
  p.max_range_m = max_range;
  return p;
}

/// Stock OctoMap on the raw cloud.
void insertStock(octomap::OcTree& tree, const RawCloud& raw, double max_range) {
  octomap::Pointcloud pc;
  for (const point3d& p : raw.points) pc.push_back(p);
  tree.insertPointCloud(pc, raw.origin, max_range, false, false);
}

IntegrationResult insertSwap(Integrator& integrator, const RawCloud& raw, const FilterParams& fp) {
  ValidatedCloud cloud;
  const FilterReport report = CloudFilter(fp).filter(raw, cloud);
  EXPECT_TRUE(report.accepted()) << toString(report.verdict);
  return integrator.integrate(cloud);
}

RawCloud wallScan(point3d origin, float wall_x) {
  RawCloud c;
  c.origin = origin;
  for (float y = -3.0f; y <= 3.0f; y += 0.07f) {
    for (float z = -1.0f; z <= 3.0f; z += 0.09f) c.points.emplace_back(wall_x, y, z);
  }
  return c;
}

TEST(Integrator, RaysToAWallEqualStockExactly) {
  const RawCloud scan = wallScan(point3d(0.05f, 0.13f, 1.02f), 6.3f);
  octomap::OcTree stock(kRes), fast(kRes);
  insertStock(stock, scan, 50.0);
  Integrator integrator(fast, wideBounds());
  const IntegrationResult r = insertSwap(integrator, scan, filterParams(wideBounds(), 50.0));
  EXPECT_GT(r.occupied_updates, 100u);
  EXPECT_GT(r.free_updates, 1000u);
  // Near the sensor the rays cross every voxel of whole octree nodes, which are updated at once.
  EXPECT_GT(r.whole_node_updates, 100u);
  EXPECT_LT(r.whole_node_updates, r.free_updates);
  EXPECT_TRUE(stock == fast);  // same structure, same log-odds
  const MapComparison cmp = compareMaps(stock, fast);
  EXPECT_TRUE(cmp.sameClasses());
  EXPECT_EQ(cmp.log_odds_mismatches, 0u);
  EXPECT_EQ(fast.search(fast.coordToKey(point3d(6.3f, 0.0f, 1.0f)))->getLogOdds(), fast.getProbHitLog());
}

TEST(Integrator, RepeatedScansClampAndPruneLikeStock) {
  octomap::OcTree stock(kRes), fast(kRes);
  IntegratorParams parallel_params;
  parallel_params.min_parallel_updates = 1;
  Integrator integrator(fast, wideBounds(), parallel_params);
  for (int i = 0; i < 12; ++i) {
    const RawCloud scan = wallScan(point3d(0.05f + 0.01f * i, 0.1f, 1.0f), 6.3f);
    insertStock(stock, scan, 50.0);
    insertSwap(integrator, scan, filterParams(wideBounds(), 50.0));
  }
  EXPECT_TRUE(stock == fast);
  EXPECT_EQ(stock.size(), fast.size());
}

TEST(Integrator, UpdatesIntoPrunedRegionsLikeStock) {
  // Clamped pruned blocks around the sensor (free, 2^n aligned so each is one node; occupied
  // beside it): the parallel pass must expand them exactly where stock does, above its cut depth
  // (while building paths) and below it (inside a worker's subtree).
  for (const int block : {16, 32}) {
    octomap::OcTree stock(kRes), fast(kRes);
    const auto fill = [&](const octomap::OcTreeKey& base, int size, bool occupied) {
      for (int x = 0; x < size; ++x) {
        for (int y = 0; y < size; ++y) {
          for (int z = 0; z < size; ++z) {
            const octomap::OcTreeKey k(base[0] + x, base[1] + y, base[2] + z);
            for (int r = 0; r < 6; ++r) {
              stock.updateNode(k, occupied, false);
              fast.updateNode(k, occupied, false);
            }
          }
        }
      }
    };
    fill(octomap::OcTreeKey(32768, 32768, 32768), block, false);
    fill(octomap::OcTreeKey(32768 - 16, 32768, 32768), 16, true);
    ASSERT_TRUE(stock == fast);
    ASSERT_LE(stock.getNumLeafNodes(), 2u);
    IntegratorParams parallel_params;
    parallel_params.min_parallel_updates = 1;
    Integrator integrator(fast, wideBounds(), parallel_params);
    for (int i = 0; i < 3; ++i) {
      const RawCloud scan = wallScan(point3d(0.05f + 0.3f * i, 0.1f, 1.0f), 6.3f - 0.5f * i);
      insertStock(stock, scan, 50.0);
      insertSwap(integrator, scan, filterParams(wideBounds(), 50.0));
      ASSERT_TRUE(stock == fast) << "block " << block << " scan " << i;
    }
    EXPECT_EQ(integrator.statistics(), computeStatistics(fast, integrator.keyBox()));
  }
}

TEST(Integrator, KeepOccupiedSurvivesRaysThatPassThrough) {
  // A wall at 6.3 m, then three scans of a wall behind it whose rays pass through its voxels.
  auto run = [](bool keep) {
    octomap::OcTree tree(kRes);
    IntegratorParams params;
    params.keep_occupied = keep;
    Integrator integrator(tree, wideBounds(), params);
    const point3d origin(0.05f, 0.13f, 1.02f);
    insertSwap(integrator, wallScan(origin, 6.3f), filterParams(wideBounds(), 50.0));
    for (int i = 0; i < 3; ++i) insertSwap(integrator, wallScan(origin, 8.3f), filterParams(wideBounds(), 50.0));
    return classAt(tree, tree.coordToKey(point3d(6.3f, 0.13f, 1.0f)));
  };
  EXPECT_EQ(run(false), VoxelClass::kFree);  // stock behaviour: cleared
  EXPECT_EQ(run(true), VoxelClass::kOccupied);
}

TEST(Integrator, MaxRangeRaysClearButDoNotOccupy) {
  RawCloud scan;
  scan.origin = point3d(0, 0, 1);
  for (int i = 0; i < 360; i += 3) {
    const double a = i * M_PI / 180.0;
    scan.points.emplace_back(float(12 * std::cos(a)), float(12 * std::sin(a)), 1.0f);  // beyond range
    scan.flags.push_back(kPointHit);
    scan.points.emplace_back(float(2 * std::cos(a)), float(2 * std::sin(a)), 3.0f);  // no return
    scan.flags.push_back(kPointNoReturn);
  }
  const double max_range = 8.0;
  octomap::OcTree stock(kRes), fast(kRes);
  Integrator integrator(fast, wideBounds());
  ValidatedCloud cloud;
  const FilterReport report = CloudFilter(filterParams(wideBounds(), max_range)).filter(scan, cloud);
  ASSERT_TRUE(report.accepted());
  EXPECT_EQ(report.hits, 0u);
  EXPECT_EQ(report.hits_beyond_max_range, 120u);
  EXPECT_EQ(report.max_range_rays, 240u);
  integrator.integrate(cloud);
  EXPECT_EQ(integrator.statistics().occupied_voxels, 0u);
  EXPECT_GT(integrator.statistics().free_voxels, 500u);
  EXPECT_EQ(classAt(fast, fast.coordToKey(point3d(7.0f, 0.0f, 1.0f))), VoxelClass::kFree);
  EXPECT_EQ(classAt(fast, fast.coordToKey(point3d(9.0f, 0.0f, 1.0f))), VoxelClass::kUnknown);

  // Stock gets the beyond-range hits as they are; its no-return convention is "beyond max range".
  RawCloud stock_scan = scan;
  for (size_t i = 0; i < stock_scan.points.size(); ++i) {
    if (stock_scan.flags[i] == kPointNoReturn) {
      stock_scan.points[i] = scan.origin + (scan.points[i] - scan.origin).normalized() * float(2 * max_range);
    }
  }
  insertStock(stock, stock_scan, max_range);
  const MapComparison cmp = compareMaps(stock, fast);
  EXPECT_GT(cmp.agreement(), 0.995);
  EXPECT_EQ(cmp.counts[int(VoxelClass::kOccupied)][int(VoxelClass::kOccupied)], 0u);
}

TEST(Integrator, ClipsRaysToTheBounds) {
  const Bounds bounds{point3d(-2, -2, 0), point3d(4, 2, 2)};
  const RawCloud scan = wallScan(point3d(0.05f, 0.1f, 1.0f), 6.3f);  // wall outside the bounds
  octomap::OcTree stock(kRes), fast(kRes);
  insertStock(stock, scan, 50.0);
  Integrator integrator(fast, bounds);
  const IntegrationResult r = insertSwap(integrator, scan, filterParams(bounds, 50.0));
  EXPECT_EQ(r.occupied_updates, 0u);
  const KeyBox box = keyBoxOf(fast, bounds);
  for (auto it = fast.begin_leafs(), end = fast.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getIndexKey();
    const int size = 1 << (16 - it.getDepth());
    const octomap::OcTreeKey last(k[0] + size - 1, k[1] + size - 1, k[2] + size - 1);
    ASSERT_TRUE(box.contains(k) && box.contains(last)) << "leaf outside the bounds";
  }
  const MapComparison in_box = compareMaps(stock, fast, box);
  EXPECT_TRUE(in_box.sameClasses());
  EXPECT_GT(in_box.unionKnown(), 1000u);
  EXPECT_EQ(integrator.statistics(), computeStatistics(fast, box));
  EXPECT_EQ(integrator.statistics().unknown_voxels + integrator.statistics().free_voxels +
                integrator.statistics().occupied_voxels,
            box.voxelCount());
}

/// Rays along the axes (the other two never step), along diagonals, into the origin's own voxel,
/// and out of the bounds through each of the six faces, on the dense bitset and on the sparse
/// lists: the in-bounds map equals stock's.
TEST(Integrator, RaysAlongAxesAndThroughEveryFaceEqualStock) {
  const Bounds bounds{point3d(-1.3f, -0.9f, -0.7f), point3d(1.1f, 1.5f, 0.9f)};
  RawCloud scan;
  scan.origin = point3d(0.05f, 0.1f, 0.1f);
  const point3d o = scan.origin;
  for (const float d : {0.5f, 0.9f, 3.0f}) {  // inside, and out through the face ahead
    for (int axis = 0; axis < 3; ++axis) {
      for (const float sign : {1.0f, -1.0f}) {
        point3d p = o;
        p(axis) += sign * d;
        scan.points.push_back(p);
      }
    }
    for (const float sx : {1.0f, -1.0f}) {
      for (const float sy : {1.0f, -1.0f}) {
        for (const float sz : {1.0f, -1.0f}) scan.points.emplace_back(o.x() + sx * d, o.y() + sy * d, o.z() + sz * d);
      }
    }
  }
  scan.points.emplace_back(o.x() + 0.01f, o.y(), o.z());  // the origin's own voxel: no free voxel
  octomap::OcTree stock(kRes);
  insertStock(stock, scan, 50.0);
  for (const uint64_t max_dense : {uint64_t(1) << 28, uint64_t(64)}) {
    octomap::OcTree fast(kRes);
    IntegratorParams params;
    params.max_dense_voxels = max_dense;
    Integrator integrator(fast, bounds, params);
    const IntegrationResult r = insertSwap(integrator, scan, filterParams(bounds, 50.0));
    EXPECT_GT(r.free_updates, 50u);
    const KeyBox box = keyBoxOf(fast, bounds);
    const MapComparison in_box = compareMaps(stock, fast, box);
    EXPECT_TRUE(in_box.sameClasses()) << "max_dense_voxels " << max_dense;
    EXPECT_EQ(in_box.log_odds_mismatches, 0u) << "max_dense_voxels " << max_dense;
    EXPECT_EQ(integrator.statistics(), computeStatistics(fast, box));
  }
}

TEST(Integrator, OriginOutsideKeyBoxIntegratesNothing) {
  octomap::OcTree fast(kRes);
  Integrator integrator(fast, Bounds{point3d(0, 0, 0), point3d(1, 1, 1)});
  ValidatedCloud cloud;
  cloud.origin = point3d(5, 5, 5);
  cloud.hits = {point3d(5.5f, 5, 5)};
  cloud.hit_semantic_ids = {0};
  EXPECT_EQ(integrator.integrate(cloud).rays, 0u);
  EXPECT_EQ(fast.size(), 0u);
}

class SceneTest : public ::testing::Test {
 protected:
  static LidarModel smallLidar() {
    LidarModel l;
    l.channels = 16;
    l.points_per_channel = 256;
    l.max_range_m = 15.0;
    return l;
  }
};

TEST_F(SceneTest, RandomSceneMatchesStock) {
  auto source = SyntheticLidarSource::plantPath(3, 7, smallLidar());
  const Bounds bounds = source->bounds();
  octomap::OcTree stock(kRes), fast(kRes), fast_bounded(kRes), sparse(kRes), single(kRes), one_wide(kRes);
  IntegratorParams sparse_params;
  sparse_params.max_dense_voxels = 64;  // forces the sort+unique path
  IntegratorParams single_params;
  single_params.num_threads = 1;
  IntegratorParams one_wide_params;
  one_wide_params.four_wide_cast = false;  // one ray at a time (also where the CPU has no AVX2)
  IntegratorParams parallel_params;
  parallel_params.min_parallel_updates = 1;  // split the tree pass over threads even for small scans
  Integrator unbounded(fast, fullKeyBox(), parallel_params);
  Integrator bounded(fast_bounded, bounds, parallel_params);
  Integrator sparse_integrator(sparse, fullKeyBox(), sparse_params);
  Integrator single_integrator(single, fullKeyBox(), single_params);
  Integrator one_wide_integrator(one_wide, fullKeyBox(), one_wide_params);
  const float e = float(kRes * 32768 * 0.99);
  const FilterParams everywhere = filterParams(Bounds{point3d(-e, -e, -e), point3d(e, e, e)}, 15.0);
  for (size_t i = 0; i < source->scanCount(); ++i) {
    const RawCloud scan = source->scan(i);
    insertStock(stock, scan, 15.0);
    insertSwap(unbounded, scan, everywhere);
    insertSwap(bounded, scan, filterParams(bounds, 15.0));
    insertSwap(sparse_integrator, scan, everywhere);
    insertSwap(single_integrator, scan, everywhere);
    insertSwap(one_wide_integrator, scan, everywhere);
  }
  const MapComparison all = compareMaps(stock, fast);
  EXPECT_GE(all.agreement(), 0.995);
  EXPECT_TRUE(stock == fast) << "agreement " << all.agreement();
  EXPECT_TRUE(fast == sparse);
  EXPECT_TRUE(fast == single);
  EXPECT_TRUE(fast == one_wide);
  const KeyBox box = keyBoxOf(fast_bounded, bounds);
  const MapComparison in_box = compareMaps(stock, fast_bounded, box);
  EXPECT_GE(in_box.agreement(), 0.995);
  EXPECT_TRUE(in_box.sameClasses());
  EXPECT_EQ(bounded.statistics(), computeStatistics(fast_bounded, box));
}

TEST_F(SceneTest, ChangedKeysAreExactlyTheClassChanges) {
  auto source = SyntheticLidarSource::plantPath(3, 3, smallLidar());
  octomap::OcTree fast(kRes);
  IntegratorParams parallel_params;
  parallel_params.min_parallel_updates = 1;
  Integrator integrator(fast, source->bounds(), parallel_params);
  const KeyBox box = integrator.keyBox();
  for (size_t i = 0; i < source->scanCount(); ++i) {
    const octomap::OcTree before(fast);
    const IntegrationResult r = insertSwap(integrator, source->scan(i), filterParams(source->bounds(), 15.0));
    ASSERT_FALSE(r.changed.empty());
    for (const ChangedVoxel& c : r.changed) {
      ASSERT_EQ(classAt(before, c.key), c.before);
      ASSERT_EQ(classAt(fast, c.key), c.after);
      ASSERT_NE(c.before, c.after);
    }
    const MapComparison cmp = compareMaps(before, fast, box);
    EXPECT_EQ(cmp.unionKnown() - cmp.agreeing(), r.changed.size());
    EXPECT_EQ(integrator.statistics(), computeStatistics(fast, box));
  }
}

TEST(Statistics, CountsPrunedLeavesByOverlap) {
  octomap::OcTree tree(kRes);
  // An 8x8x8 block of free voxels prunes to one depth-13 leaf; the box cuts it in half.
  const octomap::OcTreeKey base(32768, 32768, 32768);
  for (int x = 0; x < 8; ++x) {
    for (int y = 0; y < 8; ++y) {
      for (int z = 0; z < 8; ++z) {
        tree.updateNode(octomap::OcTreeKey(base[0] + x, base[1] + y, base[2] + z), false, false);
      }
    }
  }
  tree.updateNode(octomap::OcTreeKey(base[0] + 20, base[1], base[2]), true, false);
  ASSERT_LT(tree.getNumLeafNodes(), 10u);
  const KeyBox box{octomap::OcTreeKey(base[0] + 4, base[1], base[2]),
                   octomap::OcTreeKey(base[0] + 20, base[1] + 9, base[2] + 9)};
  const MapStatistics s = computeStatistics(tree, box);
  EXPECT_EQ(s.free_voxels, 4u * 8 * 8);
  EXPECT_EQ(s.occupied_voxels, 1u);
  EXPECT_EQ(s.unknown_voxels, box.voxelCount() - 4 * 8 * 8 - 1);
  EXPECT_NEAR(s.freeVolumeM3(), 256 * 0.008, 1e-9);
}

TEST(Integrator, RejectsBadSetup) {
  octomap::OcTree tree(kRes);
  EXPECT_THROW(Integrator(tree, Bounds{point3d(1, 0, 0), point3d(0, 1, 1)}), MappingError);
  EXPECT_THROW(Integrator(tree, Bounds{point3d(0, 0, 0), point3d(1e7f, 1, 1)}), MappingError);
  IntegratorParams p;
  p.num_threads = 0;
  EXPECT_THROW(Integrator(tree, wideBounds(), p), core::ParamError);
}

TEST(Morton, RoundTripsAndOrdersLikeTheTree) {
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const octomap::OcTreeKey k(rng() & 0xFFFF, rng() & 0xFFFF, rng() & 0xFFFF);
    ASSERT_EQ(morton::decode(morton::encode(k)), k);
    // Top 3-bit group is the root's child index.
    ASSERT_EQ(unsigned(morton::encode(k) >> 45), unsigned(octomap::computeChildIdx(k, 15)));
  }
}

TEST(RadixSort, SortsLikeStdSort) {
  std::mt19937_64 rng(5);
  std::vector<uint64_t> v(5000), buffer;
  for (auto& x : v) x = (rng() & ((uint64_t(1) << 49) - 1)) | (uint64_t(1) << 40);
  std::vector<uint64_t> expected = v;
  std::sort(expected.begin(), expected.end());
  radixSort(v, buffer);
  EXPECT_EQ(v, expected);
}

TEST(Discretize, KeepsTheFirstPointOfEachVoxelInMortonOrder) {
  octomap::OcTree tree(kRes);
  // Below and above 2^16 points (the sort packs the point index into 16 bits below it).
  for (const size_t n : {size_t(5000), size_t(70000)}) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> coord(-1.0f, 1.0f);  // 10^3 voxels: many points share one
    ValidatedCloud cloud;
    for (size_t i = 0; i < n; ++i) {
      cloud.hits.emplace_back(coord(rng), coord(rng), coord(rng));
      cloud.hit_semantic_ids.push_back(int32_t(i));
    }
    for (size_t i = 0; i < n / 2; ++i) cloud.max_range_ends.emplace_back(coord(rng), coord(rng), coord(rng));
    // The definition: per voxel code, the point with the smallest index.
    const auto expected = [&](const std::vector<point3d>& points) {
      std::map<uint64_t, size_t> first;
      for (size_t i = 0; i < points.size(); ++i) first.emplace(morton::encode(tree.coordToKey(points[i])), i);
      std::vector<size_t> order;
      for (const auto& [code, i] : first) order.push_back(i);
      return order;
    };
    const auto hits = expected(cloud.hits), ends = expected(cloud.max_range_ends);
    const ValidatedCloud input = cloud;
    discretizeEndpoints(cloud, tree);
    ASSERT_EQ(cloud.hits.size(), hits.size()) << n << " points";
    ASSERT_LT(hits.size(), n / 2) << "the test wants voxels with many points";
    for (size_t j = 0; j < hits.size(); ++j) {
      ASSERT_EQ(cloud.hits[j], input.hits[hits[j]]) << n << " points, voxel " << j;
      ASSERT_EQ(cloud.hit_semantic_ids[j], int32_t(hits[j]));
    }
    ASSERT_EQ(cloud.max_range_ends.size(), ends.size());
    for (size_t j = 0; j < ends.size(); ++j) ASSERT_EQ(cloud.max_range_ends[j], input.max_range_ends[ends[j]]);
  }
}

}  // namespace
}  // namespace swap::mapping
