#pragma once
// A process-local copy of swap_mapping's OctoMap, kept in sync from `swap/map/snapshot` (full
// octree, transient local) and `swap/map/update` (changed voxels with a sequence number).
//
// Updates are applied only in sequence. A replica that joins late, or misses an update, holds
// the out-of-order updates back (bounded) and resynchronises at the next snapshot. Queries and
// updates may come from different threads: reads take a shared lock.

#include <octomap/OcTree.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <memory>
#include <shared_mutex>
#include <string>

#include "core/geometry.hpp"
#include "map/voxel_types.hpp"
#include "swap_msgs/map.h"

namespace swap::map {

/// Packs an OcTreeKey as on the wire: k0 | k1 << 16 | k2 << 32.
inline uint64_t packKey(const octomap::OcTreeKey& k) {
  return uint64_t(k[0]) | (uint64_t(k[1]) << 16) | (uint64_t(k[2]) << 32);
}
inline octomap::OcTreeKey unpackKey(uint64_t packed) {
  return octomap::OcTreeKey(static_cast<uint16_t>(packed & 0xFFFF), static_cast<uint16_t>((packed >> 16) & 0xFFFF),
                            static_cast<uint16_t>((packed >> 32) & 0xFFFF));
}

/// Sequence numbers of the map (MapUpdate.seq, MapSnapshot.seq): a restart epoch of the mapping
/// service in the top bits, the map's revision within that epoch below.
constexpr int kEpochShift = 40;
inline uint64_t epochOf(uint64_t seq) { return seq >> kEpochShift; }

/// What a replica holds at most, so that a snapshot cannot make it allocate without bound.
struct ReplicaLimits {
  /// Voxels in a snapshot's bounds at its resolution (the planner keeps a grid of them).
  uint64_t max_voxels = uint64_t(1) << 28;
  /// Bytes of updates held back while waiting for a gap to close (the oldest go first).
  std::size_t max_buffered_bytes = std::size_t(64) << 20;
};

/// Serialises a tree as MapSnapshot.octree expects (map codec, full format with log-odds).
std::vector<uint8_t> serializeTree(const octomap::OcTree& tree);
/// Parses MapSnapshot.octree with the map codec's validated reader (structure, depth, sizes and
/// values checked before OctoMap reads it: a crafted snapshot cannot crash a replica); throws
/// MapCodecError on a malformed stream.
std::unique_ptr<octomap::OcTree> deserializeTree(const std::vector<uint8_t>& bytes);

class MapReplica {
 public:
  enum class Result {
    kApplied,   ///< the replica advanced
    kStale,     ///< older than or equal to what the replica holds: ignored
    kBuffered,  ///< an update ahead of a gap: held until the gap closes or a snapshot arrives
    kRejected   ///< malformed (resolution mismatch, sizes differ, corrupt octree)
  };

  explicit MapReplica(ReplicaLimits limits = {}) : limits_(limits) {}

  /// Replaces the map when the snapshot is newer; then applies buffered updates that follow it.
  Result applySnapshot(const swap::msgs::mapping::MapSnapshot& snapshot, std::string* why = nullptr);
  /// Receives each voxel an update sets (key, log-odds, occupied by the tree's threshold), so a
  /// mirror of the map (the planner's grid) follows the same updates without decoding them again.
  using VoxelSink = std::function<void(const octomap::OcTreeKey&, float log_odds, bool occupied)>;
  /// Applies an update that directly follows the current sequence number, then the buffered ones
  /// that follow it; `sink` sees every voxel of every update applied.
  Result applyUpdate(const swap::msgs::mapping::MapUpdate& update, std::string* why = nullptr,
                     const VoxelSink& sink = {});

  /// True once a snapshot has been applied.
  bool ready() const;
  uint64_t seq() const;
  double resolution() const;
  core::Aabb bounds() const;
  swap::msgs::mapping::MapStats stats() const;

  /// State of the finest voxel containing `p` (outside the tree: unknown).
  VoxelClass state(const core::Vec3& p) const;
  /// Casts a ray through known free space: the first occupied voxel within `range` (its centre),
  /// or nothing if the ray meets only free voxels, leaves the map, or enters unknown space
  /// (`stopped_at_unknown` tells which).
  std::optional<core::Vec3> castRay(const core::Vec3& origin, const core::Vec3& direction, double range,
                                    bool* stopped_at_unknown = nullptr) const;
  /// Voxel counts in an axis-aligned box at the finest resolution (unknown = neither).
  struct BoxCounts {
    uint64_t free = 0, occupied = 0, unknown = 0;
  };
  BoxCounts countInBox(const core::Aabb& box) const;
  /// Runs `f` with the tree under a shared lock (no map change while it runs). Not before ready().
  void read(const std::function<void(const octomap::OcTree&)>& f) const;
  /// The current tree, no copy: the replica's shared lock is held as long as the returned pointer
  /// or a copy of it lives, so no update changes the tree meanwhile (updates wait). For FCL, which
  /// wants a shared_ptr. Null before ready(). Release it before applying updates on this thread.
  std::shared_ptr<const octomap::OcTree> lockedTree() const;

  /// Stale samples in a row after which the next snapshot is taken whatever its number.
  static constexpr int kStaleRunToResync = 20;

 private:
  Result stale();
  std::string rejectSnapshot(const swap::msgs::mapping::MapSnapshot& snapshot) const;
  void applyVoxels(const swap::msgs::mapping::MapUpdate& update, const VoxelSink& sink);
  void drainBuffered(const VoxelSink& sink);

  mutable std::shared_mutex mutex_;
  std::unique_ptr<octomap::OcTree> tree_;
  uint64_t seq_ = 0;
  core::Aabb bounds_;
  swap::msgs::mapping::MapStats stats_;
  std::map<uint64_t, swap::msgs::mapping::MapUpdate> buffered_;
  std::size_t buffered_bytes_ = 0;
  int stale_run_ = 0;
  ReplicaLimits limits_;
};

}  // namespace swap::map
