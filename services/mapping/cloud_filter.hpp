// Validation of incoming sensor clouds before they touch the map: every point is either
// integrated (as a hit or as a max-range ray) or counted under the reason it was dropped.
#pragma once

#include "core/params.hpp"
#include "map/voxel_types.hpp"

#include <octomap/octomap_types.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace swap::mapping {

// The mapping core speaks the map's vocabulary (common/map/voxel_types.hpp).
using map::Bounds;
using map::classAt;
using map::classOf;
using map::fullKeyBox;
using map::KeyBox;
using map::keyBoxOf;
using map::MappingError;
using map::toString;
using map::VoxelClass;
namespace morton = map::morton;

/// Per-point return flag as it arrives on the wire.
enum PointFlag : uint8_t {
  kPointHit = 0,       ///< the beam returned from a surface at this point
  kPointNoReturn = 1,  ///< nothing within range; the point only gives the beam direction
};

/// A cloud as the sensor delivered it (world frame, metres).
struct RawCloud {
  octomap::point3d origin;                ///< sensor origin
  std::vector<octomap::point3d> points;   ///< end points (hits) or direction points (no-return)
  std::vector<uint8_t> flags;             ///< PointFlag per point; empty = all hits
  std::vector<int32_t> semantic_ids;      ///< per point, 0 = no semantic; empty = all 0
};

/// Filter parameters; validate() throws core::ParamError naming the mapping config's key.
struct FilterParams {
  Bounds bounds;                 ///< exploration volume; the sensor origin must lie inside
  double max_range_m = 50.0;     ///< longer hits become max-range rays (free space only)
  double min_range_m = 0.0;      ///< shorter hits are dropped (self hits); 0 disables
  size_t max_points = 1u << 18;  ///< clouds with more points are rejected whole

  void validate() const;
};

/// Outcome of a whole cloud.
enum class CloudVerdict : uint8_t {
  kAccepted,          ///< at least one ray to integrate
  kEmpty,             ///< no points at all
  kTooManyPoints,     ///< over FilterParams::max_points
  kSizeMismatch,      ///< flags or semantic ids do not match the point count
  kOriginNotFinite,   ///< NaN/inf sensor origin
  kOriginOutOfBounds, ///< sensor origin outside the exploration volume
  kNoUsablePoints,    ///< every point was dropped
};

const char* toString(CloudVerdict v);

/// Counts per reason; for an accepted cloud input_points = hits + max_range_rays + dropped().
struct FilterReport {
  CloudVerdict verdict = CloudVerdict::kEmpty;
  size_t input_points = 0;
  size_t hits = 0;                   ///< integrated as free ray + occupied end point
  size_t max_range_rays = 0;         ///< integrated as free ray up to max range (incl. converted hits)
  size_t hits_beyond_max_range = 0;  ///< hits longer than max range, converted to max-range rays
  size_t hits_outside_bounds = 0;    ///< hits whose end lies outside the bounds (ray is clipped there)
  size_t dropped_non_finite = 0;     ///< NaN/inf coordinates
  size_t dropped_zero_length = 0;    ///< point equals the origin: no direction
  size_t dropped_below_min_range = 0;
  size_t dropped_invalid_flag = 0;   ///< flag value neither hit nor no-return

  bool accepted() const { return verdict == CloudVerdict::kAccepted; }
  size_t dropped() const {
    return dropped_non_finite + dropped_zero_length + dropped_below_min_range + dropped_invalid_flag;
  }
};

/// A cloud that passed validation: finite, origin inside bounds, every ray within max range.
struct ValidatedCloud {
  octomap::point3d origin;
  std::vector<octomap::point3d> hits;             ///< end points to mark occupied
  std::vector<int32_t> hit_semantic_ids;          ///< parallel to hits
  std::vector<octomap::point3d> max_range_ends;   ///< free-only rays, ending exactly at max range

  size_t rayCount() const { return hits.size() + max_range_ends.size(); }
  /// End of ray i: the hits first, then the max-range ends.
  const octomap::point3d& rayEnd(size_t i) const { return i < hits.size() ? hits[i] : max_range_ends[i - hits.size()]; }
};

/// Validates raw clouds against FilterParams. Stateless and thread-safe.
class CloudFilter {
 public:
  explicit CloudFilter(FilterParams params);

  /// Fills `out` (cleared first) and reports what happened to each point. A rejected cloud leaves
  /// `out` empty, so nothing of it can reach the map.
  FilterReport filter(const RawCloud& cloud, ValidatedCloud& out) const;

  const FilterParams& params() const { return params_; }

 private:
  FilterParams params_;
};

/// Stamp check for one stream.
enum class StampVerdict : uint8_t { kAccepted, kStale, kOutOfOrder, kDuplicate, kFromFuture };

const char* toString(StampVerdict v);

/// StampGate parameters (nanoseconds, the config's stamps.*_s); validate() throws core::ParamError
/// naming the key in the `stamps` section.
struct StampGateParams {
  int64_t max_age_ns = 1'000'000'000;      ///< older than now - max_age is stale
  int64_t reorder_tolerance_ns = 0;        ///< accept stamps this much older than the newest accepted
  int64_t max_future_ns = 100'000'000;     ///< newer than now + this is from the future (clock skew)

  void validate() const;
};

/// Rejects stale, duplicated, out-of-order and future stamps of one sensor stream.
class StampGate {
 public:
  explicit StampGate(StampGateParams params = {});

  /// Checks a stamp against the clock `now_ns`; accepted stamps advance the newest stamp.
  StampVerdict check(int64_t stamp_ns, int64_t now_ns);
  /// Forgets the stream history (e.g. after a simulator reset).
  void reset() { newest_.reset(); }
  std::optional<int64_t> newest() const { return newest_; }

 private:
  StampGateParams params_;
  std::optional<int64_t> newest_;
};

}  // namespace swap::mapping
