// Moving maps around: compact deltas of changed voxels, full snapshots (OctoMap binary or full
// format) as byte vectors, voxel-for-voxel comparison, and crash-safe persistence.
#pragma once

#include "map/voxel_types.hpp"

#include <octomap/OcTree.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swap::map {

/// Bytes or a file could not be decoded; the message says where and why.
class MapCodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One voxel's new state in a delta; class kUnknown deletes the voxel.
struct VoxelChange {
  octomap::OcTreeKey key;
  VoxelClass cls = VoxelClass::kUnknown;
  float log_odds = 0.0f;  ///< used by the log-odds encoding
};

/// How delta values travel: exact log-odds (4 bytes + key) or class only (1 byte + key).
enum class DeltaEncoding : uint8_t { kLogOdds = 0, kClass = 1 };

/// A set of voxel states at one resolution (finest level keys).
struct MapDelta {
  double resolution = 0.0;
  /// Which field applyDelta trusts: log_odds, or cls (mapped to the tree's clamping bounds).
  /// Decoded log-odds entries get cls by the default threshold (log-odds >= 0 = occupied).
  DeltaEncoding values = DeltaEncoding::kLogOdds;
  std::vector<VoxelChange> voxels;
};

/// Serialises a delta: header, keys sorted in Morton order and delta-varint coded, values, CRC-32.
std::vector<uint8_t> encodeDelta(const MapDelta& delta, DeltaEncoding encoding);
/// Parses encodeDelta output; throws MapCodecError on any malformed, truncated or corrupt input.
MapDelta decodeDelta(const uint8_t* data, size_t size);
inline MapDelta decodeDelta(const std::vector<uint8_t>& bytes) { return decodeDelta(bytes.data(), bytes.size()); }

/// Applies a delta to `tree` (same resolution, else MapCodecError). Class-only values become the
/// tree's clamping bounds (free -> min, occupied -> max).
void applyDelta(octomap::OcTree& tree, const MapDelta& delta);

/// Makes one finest-level voxel unknown (expanding a pruned parent so its other voxels stay).
/// Used instead of OcTree::deleteNode, which trips an assertion in OctoMap 1.9.7.
void deleteVoxel(octomap::OcTree& tree, const octomap::OcTreeKey& key);

/// Snapshot formats: OctoMap's binary (.bt, free/occupied only, compact) or full (.ot, log-odds).
enum class SnapshotFormat : uint8_t { kBinary = 0, kFull = 1 };

/// The tree in OctoMap's stream format (readable by octovis and octomap tools).
std::vector<uint8_t> writeSnapshot(const octomap::OcTree& tree, SnapshotFormat format);
/// Parses a snapshot (format from its header, or only `expected`). The node stream is checked for
/// structure, depth, truncation and non-finite values before OctoMap reads it; throws
/// MapCodecError. A binary stream makes up to 8 nodes of every 2 bytes (about 100 bytes of tree
/// per byte): where a peer sends the stream, ask for the full format (5 bytes a node).
std::unique_ptr<octomap::OcTree> readSnapshot(const uint8_t* data, size_t size,
                                              std::optional<SnapshotFormat> expected = std::nullopt);
inline std::unique_ptr<octomap::OcTree> readSnapshot(const std::vector<uint8_t>& bytes) {
  return readSnapshot(bytes.data(), bytes.size());
}

/// Voxel-for-voxel class comparison at the finest resolution (pruned leaves expanded implicitly).
struct MapComparison {
  uint64_t counts[3][3] = {};       ///< [class in a][class in b]; [unknown][unknown] stays 0
  uint64_t log_odds_mismatches = 0; ///< voxels known in both whose log-odds differ by > tolerance

  uint64_t unionKnown() const;
  uint64_t agreeing() const { return counts[1][1] + counts[2][2]; }
  /// Share of the union of known voxels whose class agrees (1 when both maps are empty).
  double agreement() const;
  bool sameClasses() const { return agreeing() == unionKnown(); }
};

/// Compares two trees of equal resolution (MapCodecError otherwise), optionally inside a key box.
MapComparison compareMaps(const octomap::OcTree& a, const octomap::OcTree& b,
                          const std::optional<KeyBox>& box = std::nullopt, float log_odds_tolerance = 1e-4f);

/// Writes `tree` to `path` crash-safely: temp file in the same directory, fsync, rename, fsync of
/// the directory. ".bt" / ".ot" paths get plain OctoMap files; anything else gets the swap
/// container (full format + length + CRC-32, so corruption is detected on load). Throws
/// MapCodecError on I/O failure; the old file survives a failed save.
void saveAtomically(const octomap::OcTree& tree, const std::string& path);
/// Loads a swap container, .bt or .ot file; throws MapCodecError naming the file and the problem.
std::unique_ptr<octomap::OcTree> load(const std::string& path);
/// Exports the standard OctoMap binary file (.bt) for octovis and friends, atomically.
void exportBt(const octomap::OcTree& tree, const std::string& path);

}  // namespace swap::map
