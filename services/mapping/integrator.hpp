// Fast scan integration into an OctoMap OcTree, producing the map of stock
// OcTree::insertPointCloud(cloud, origin, max_range, lazy_eval=false, discretize=false) restricted
// to a key box (the exploration volume): rays are cast with stock's own DDA arithmetic, but
// collected in a dense scratch bitset (2 threads), sorted in Morton order and applied to the tree
// in one depth-first pass that visits every touched inner node once (split over threads by
// subtree for large scans).
#pragma once

#include "mapping/cloud_filter.hpp"
#include "map/map_codec.hpp"
#include "map/voxel_types.hpp"

#include <octomap/OcTree.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace swap::mapping {

/// Integrator tuning; validate() throws core::ParamError naming the mapping config's key.
struct IntegratorParams {
  unsigned num_threads = 2;                   ///< ray-casting and tree-update threads (1 = none started)
  uint64_t max_dense_voxels = uint64_t(1) << 28;  ///< scratch bitset bound; larger scans use sort+unique
  bool record_changes = true;                 ///< fill IntegrationResult::changed
  size_t min_parallel_updates = 65536;        ///< smaller scans update the tree on one thread
  /// Misses never clear an occupied voxel. A plate thinner than a voxel is otherwise carved away
  /// by rays grazing past it inside its voxels; keep it for static sites (stock OctoMap: false).
  bool keep_occupied = false;
  /// Casts four rays at once (AVX2, where the CPU has it; the same voxels as one at a time).
  bool four_wide_cast = true;

  void validate() const;
};

/// A voxel whose occupancy class changed in one scan.
struct ChangedVoxel {
  octomap::OcTreeKey key;
  VoxelClass before = VoxelClass::kUnknown;
  VoxelClass after = VoxelClass::kUnknown;
  float log_odds = 0.0f;  ///< value after the scan
};

/// Voxel counts inside a key box at the finest resolution.
struct MapStatistics {
  uint64_t free_voxels = 0;
  uint64_t occupied_voxels = 0;
  uint64_t unknown_voxels = 0;
  double voxel_volume_m3 = 0.0;

  double freeVolumeM3() const { return double(free_voxels) * voxel_volume_m3; }
  double occupiedVolumeM3() const { return double(occupied_voxels) * voxel_volume_m3; }
  double unknownVolumeM3() const { return double(unknown_voxels) * voxel_volume_m3; }
  bool operator==(const MapStatistics& o) const {
    return free_voxels == o.free_voxels && occupied_voxels == o.occupied_voxels && unknown_voxels == o.unknown_voxels;
  }
};

/// Counts free/occupied/unknown voxels of `tree` inside `box` by iterating its leaves:
/// O(number of leaves in the box), coarse (pruned) leaves counted by their overlap with the box.
MapStatistics computeStatistics(const octomap::OcTree& tree, const KeyBox& box);

/// What one integrate() call did.
struct IntegrationResult {
  size_t rays = 0;                  ///< rays cast
  size_t rays_out_of_key_range = 0; ///< rays whose end lies outside the octree (skipped, as stock does)
  size_t free_updates = 0;          ///< unique voxels updated as free
  size_t occupied_updates = 0;      ///< unique voxels updated as occupied
  size_t whole_node_updates = 0;    ///< of those, applied to a whole new or pruned node at once
  std::vector<ChangedVoxel> changed;  ///< class changes, in Morton order
  double cast_ms = 0.0;             ///< ray casting and per-thread Morton sort
  double sort_ms = 0.0;             ///< merge of the sorted per-thread lists
  double update_ms = 0.0;           ///< tree update
};

/// The heap a tree of `bounds` could take at full `resolution`: 64 B a voxel (a leaf, its share
/// of its parent's child array and of the inner nodes above, with malloc's headers), at most
/// 1 GiB. What the mapping service reserves by default (heap_reserve_mb: -1, core::reserveTreeHeap);
/// on the block pool (no malloc headers) the same bytes hold about twice the voxels.
std::size_t heapReserveFor(const Bounds& bounds, double resolution);

/// Integrates validated clouds into one tree, clipped to a key box, and keeps volume statistics of
/// that box up to date from the class changes it makes (exact as long as nobody else edits the
/// tree; call recomputeStatistics() after outside edits).
class Integrator {
 public:
  /// The tree must outlive the integrator. Throws MappingError on bad bounds, core::ParamError on
  /// bad parameters.
  Integrator(octomap::OcTree& tree, const Bounds& bounds, IntegratorParams params = {});
  Integrator(octomap::OcTree& tree, const KeyBox& box, IntegratorParams params = {});

  /// Integrates one scan. The origin must lie inside the key box (CloudFilter guarantees it for
  /// the same bounds); otherwise nothing is integrated and the result has rays = 0.
  IntegrationResult integrate(const ValidatedCloud& cloud);

  const MapStatistics& statistics() const { return stats_; }
  /// Recounts statistics from the tree's leaves (see computeStatistics for the cost).
  void recomputeStatistics();
  const KeyBox& keyBox() const { return box_; }
  octomap::OcTree& tree() { return tree_; }

 private:
  struct UpdateContext;
  struct UpdateTask;
  struct ScratchBox;
  struct BlockGrid;
  using TimePoint = std::chrono::steady_clock::time_point;
  void castRays(const ValidatedCloud& cloud, const octomap::OcTreeKey& origin_key, IntegrationResult& result);
  void castDense(const ValidatedCloud& cloud, const octomap::OcTreeKey& origin_key, const ScratchBox& sb,
                 const BlockGrid& grid, unsigned threads, TimePoint cast_start, IntegrationResult& result);
  void castSparse(const ValidatedCloud& cloud, const octomap::OcTreeKey& origin_key, const ScratchBox& sb,
                  unsigned threads, TimePoint cast_start, IntegrationResult& result);
  /// Calls cast_rays(thread, begin, end) for chunks of the rays, spread over `threads` threads.
  template <class CastRays>
  void runRayWorkers(size_t num_rays, unsigned threads, CastRays&& cast_rays);
  /// Calls visit for the free voxels of the valid rays in [begin, end): visit(int key[3]) with
  /// a KeyVisits grid, visit(word index, bit mask, int key[3]) with a BlockGrid.
  template <class Grid, class Visit>
  void castRange(const ValidatedCloud& cloud, const octomap::OcTreeKey& origin_key, const ScratchBox& sb,
                 const Grid& grid, size_t begin, size_t end, Visit&& visit) const;
  void applyUpdates(IntegrationResult& result);
  /// Applies updates_.front() to an empty tree through OctoMap, which creates the root; returns
  /// the change slot after the one it fills (null if changes are not recorded).
  ChangedVoxel* applyFirstToEmptyTree(ChangedVoxel* slot);
  /// The tree pass on `threads` threads, one subtree below a cut at a time.
  void applyInParallel(unsigned threads, ChangedVoxel* slots, UpdateContext& main_ctx, IntegrationResult& result);
  /// The subtrees at depth `cut` that updates_ falls into, with the paths to them built.
  std::vector<UpdateTask> tasksBelowCut(unsigned cut, ChangedVoxel* slots, UpdateContext& main_ctx);
  /// Runs `tasks` on `threads` threads; returns each thread's context.
  std::vector<UpdateContext> runUpdateTasks(std::vector<UpdateTask>& tasks, unsigned cut, unsigned threads);
  /// Applies [begin, end) below `node`; true if anything below it changed.
  bool updateRecurs(octomap::OcTreeNode* node, unsigned depth, bool node_created, const uint64_t* begin,
                    const uint64_t* end, UpdateContext& ctx);
  void refreshAbove(octomap::OcTreeNode* node, unsigned depth, unsigned cut, const uint64_t* begin,
                    const uint64_t* end, UpdateContext& ctx);
  /// True if [begin, end) updates every voxel below a node at `depth` the same way.
  bool coversUniformly(unsigned depth, const uint64_t* begin, const uint64_t* end) const;
  /// Applies the update of `*begin` to a leaf, or to a new or pruned node standing for the voxels
  /// [begin, end) that all get that update; records their class changes. True if its value changed.
  bool applyToNode(octomap::OcTreeNode* node, bool node_created, const uint64_t* begin, const uint64_t* end,
                   UpdateContext& ctx);

  octomap::OcTree& tree_;
  KeyBox box_;
  IntegratorParams params_;
  MapStatistics stats_;
  float hit_log_;
  float miss_log_;
  float clamp_min_;
  float clamp_max_;
  uint64_t presets_code_ = ~uint64_t(0);  // leaf already applied while creating the root
  bool four_wide_ = false;                // four_wide_cast, and the CPU has AVX2
  std::vector<uint64_t> updates_;        // Morton code << 1 | occupied
  std::vector<uint64_t> sort_buffer_;
  std::vector<std::vector<uint64_t>> block_bits_;  // dense path: [0] occupied, [1 + t] free of thread t
  std::vector<std::vector<uint64_t>> touched_;     // dense path: block codes first set, per bitset
  bool bits_dirty_ = false;                        // set while a scan's bits are in the bitsets
  std::vector<uint64_t> occupied_codes_;           // sparse path
  std::vector<std::vector<uint64_t>> thread_lists_;  // sparse path: free codes per thread
  std::vector<ChangedVoxel> change_slots_;  // one per update, reused across scans
  std::vector<octomap::OcTreeKey> end_keys_;
  std::vector<uint8_t> valid_;
};

/// Keeps one ray per end voxel (the first of each), as octomap's `discretize` option does: near
/// the sensor many returns end in the same voxel and their rays share almost every voxel, so this
/// is several times faster at a small cost in agreement with the full cloud (see tools/bench/mapping_bench.cpp).
void discretizeEndpoints(ValidatedCloud& cloud, const octomap::OcTree& tree);

/// Sorts 49-bit codes ascending (LSD radix sort, skipping digits that are equal in all codes).
void radixSort(std::vector<uint64_t>& codes, std::vector<uint64_t>& buffer);

/// Delta of one scan's class changes (IntegrationResult::changed), for map::encodeDelta.
map::MapDelta deltaFromChanges(const std::vector<ChangedVoxel>& changes, double resolution);

}  // namespace swap::mapping
