#include "mapping/integrator.hpp"

#include "map/octree_access.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>
#include <type_traits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace swap::mapping {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

constexpr unsigned kTreeDepth = 16;
constexpr size_t kRayChunk = 512;  // rays per work item; small enough to balance two threads

uint64_t codeOf(const int k[3], bool occupied) {
  const octomap::OcTreeKey key(static_cast<octomap::key_type>(k[0]), static_cast<octomap::key_type>(k[1]),
                               static_cast<octomap::key_type>(k[2]));
  return (morton::encode(key) << 1) | (occupied ? 1u : 0u);
}

/// True if every coordinate maps into the octree without overflowing coordToKey's int cast.
bool inKeyExtent(const octomap::OcTree& tree, const octomap::point3d& p) {
  const double half_extent = tree.getResolution() * 32768.0;
  return std::fabs(p.x()) < half_extent && std::fabs(p.y()) < half_extent && std::fabs(p.z()) < half_extent;
}

/// One ray's walk through the voxels as OcTreeBaseImpl::computeRayKeys takes it, with identical
/// arithmetic (so the voxel sequence is identical), minus the KeyRay buffer, and stopped where the
/// ray leaves a clip box. The free voxels are the origin voxel and each voxel before the end voxel.
struct RayWalk {
  int current[3];  // the voxel reached
  int step[3];
  int to_end[3];  // steps left per axis to the end voxel
  int room[3];    // steps left per axis before the clip box is left
  double t[3];
  double t_delta[3];
  double max_t;

  /// Starts at the origin voxel (the first free voxel); false if the ray has none.
  template <class Clip>
  bool start(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::OcTreeKey& key_origin,
             const octomap::point3d& end, const octomap::OcTreeKey& key_end, const Clip& clip) {
    if (key_origin == key_end) return false;  // same cell: stock adds no free voxel
    octomap::point3d direction = (end - origin);
    const float length = static_cast<float>(direction.norm());
    direction /= length;
    max_t = length;  // stock compares the double t with its float length
    const double resolution = tree.getResolution();
    constexpr int kFar = std::numeric_limits<int>::max() / 2;  // an axis the ray does not move along
    for (unsigned i = 0; i < 3; ++i) {
      current[i] = key_origin[i];
      if (direction(i) > 0.0) {
        step[i] = 1;
      } else if (direction(i) < 0.0) {
        step[i] = -1;
      } else {
        step[i] = 0;
      }
      if (step[i] != 0) {
        double voxel_border = tree.keyToCoord(key_origin[i]);
        voxel_border += static_cast<float>(step[i] * resolution * 0.5);
        t[i] = (voxel_border - origin(i)) / direction(i);
        t_delta[i] = resolution / std::fabs(direction(i));
      } else {
        t[i] = std::numeric_limits<double>::max();
        t_delta[i] = std::numeric_limits<double>::max();
      }
      // Steps left per axis replace stock's comparisons of the key with the end key and with the
      // box: the end voxel is reached when none is left on any axis, and the box is left when an
      // axis runs out of room (the box is convex and holds the origin, so only the side the ray
      // steps towards counts).
      to_end[i] = (int(key_end[i]) - current[i]) * step[i];
      room[i] = step[i] > 0 ? clip.max[i] - current[i] : step[i] < 0 ? current[i] - clip.min[i] : kFar;
    }
    return true;
  }

  /// Steps to the next free voxel; false once the walk is over.
  bool next() {
    // The axis is chosen without branches: the choice is as good as random along a ray, so a
    // branch would mispredict at about every other voxel.
    // Stock: if (tx < ty) axis = tx < tz ? x : z; else axis = ty < tz ? y : z.
    const bool x_before_y = t[0] < t[1];
    const bool on_x = x_before_y & (t[0] < t[2]);
    const bool on_y = !x_before_y & (t[1] < t[2]);
    const bool on_z = !(on_x | on_y);
    current[0] += on_x ? step[0] : 0;
    current[1] += on_y ? step[1] : 0;
    current[2] += on_z ? step[2] : 0;
    t[0] += on_x ? t_delta[0] : 0.0;
    t[1] += on_y ? t_delta[1] : 0.0;
    t[2] += on_z ? t_delta[2] : 0.0;
    to_end[0] -= on_x;
    to_end[1] -= on_y;
    to_end[2] -= on_z;
    room[0] -= on_x;
    room[1] -= on_y;
    room[2] -= on_z;
    if ((to_end[0] | to_end[1] | to_end[2]) == 0) return false;
    // Rounding can step past the end voxel; stock stops once the traversed length exceeds the ray.
    const double t_xy = t[0] < t[1] ? t[0] : t[1];
    if ((t_xy < t[2] ? t_xy : t[2]) > max_t) return false;
    return (room[0] | room[1] | room[2]) >= 0;
  }
};

/// Calls visit(int key[3]) for every free voxel of one ray (see RayWalk).
template <class Clip, class Visit>
inline void castRay(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::OcTreeKey& key_origin,
                    const octomap::point3d& end, const octomap::OcTreeKey& key_end, const Clip& clip, Visit&& visit) {
  RayWalk walk;
  if (!walk.start(tree, origin, key_origin, end, key_end, clip)) return;
  do {
    visit(walk.current);
  } while (walk.next());
}

/// Visits without a block grid: visit(int key[3]).
struct KeyVisits {};

/// One free voxel to a visit: visit(key) without a block grid, else visit(word index, bit mask, key).
template <class Grid, class Visit>
inline void visitKey(const Grid& grid, const int k[3], Visit&& visit) {
  if constexpr (std::is_same_v<Grid, KeyVisits>) {
    visit(k);
  } else {
    visit(grid.index(k), uint64_t(1) << Grid::bit(k), k);
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
#define SWAP_FOUR_WIDE_CAST 1

/// Bit `kBit` of each lane's key, interleaved x y z into a lane's bits 0 1 2.
template <int kBit>
__attribute__((target("avx2"))) inline __m256i interleavedKeyBits(const __m256i key[3]) {
  const __m256i one = _mm256_set1_epi64x(1);
  return _mm256_or_si256(_mm256_and_si256(_mm256_srli_epi64(key[0], kBit), one),
                         _mm256_or_si256(_mm256_slli_epi64(_mm256_and_si256(_mm256_srli_epi64(key[1], kBit), one), 1),
                                         _mm256_slli_epi64(_mm256_and_si256(_mm256_srli_epi64(key[2], kBit), one), 2)));
}

/// Walks four rays at once, one per AVX2 lane, each with RayWalk's arithmetic lane by lane (the
/// same IEEE operations, so each lane visits the voxels castRay would); a lane whose ray ends
/// takes the next one from start_next(RayWalk&), false once there is none. The four t chains run
/// side by side, and no branch depends on which axis a ray steps along. Visits as castRange
/// does; with a block grid, the four lanes' word indices and bit masks are computed in the
/// vector registers too, leaving only the stores to each lane.
///
/// One function over the 100-line rule on purpose: split into always-inlined steps (the four
/// lanes' registers in structs) it cast 6 % slower in the mapping benchmark (BENCHMARKS.md).
template <class Grid, class StartNext, class Visit>
__attribute__((target("avx2"))) void castFourWide(const Grid& grid, StartNext&& start_next,  // NOLINT(readability-function-size)
                                                  Visit&& visit) {
  alignas(32) int64_t cur[3][4], step[3][4], to_end[3][4], room[3][4];
  alignas(32) double t[3][4], t_delta[3][4], max_t[4];
  const auto load = [&](unsigned j) {
    RayWalk w;
    if (start_next(w)) {
      for (unsigned a = 0; a < 3; ++a) {
        cur[a][j] = w.current[a];
        step[a][j] = w.step[a];
        to_end[a][j] = w.to_end[a];
        room[a][j] = w.room[a];
        t[a][j] = w.t[a];
        t_delta[a][j] = w.t_delta[a];
      }
      max_t[j] = w.max_t;
      visitKey(grid, w.current, visit);
      return true;
    }
    for (unsigned a = 0; a < 3; ++a) {  // parked: steps in place, never ends
      cur[a][j] = step[a][j] = 0;
      to_end[a][j] = 1;
      room[a][j] = int64_t(1) << 62;
      t[a][j] = t_delta[a][j] = 0.0;
    }
    max_t[j] = std::numeric_limits<double>::infinity();
    return false;
  };
  unsigned live = 0;
  for (unsigned j = 0; j < 4; ++j) live |= unsigned(load(j)) << j;
  __m256d vt[3], vdelta[3], vmax;
  __m256i vcur[3], vstep[3], vend[3], vroom[3];
  // Lane state between memory (where rays are loaded, lane by lane) and registers (where they
  // step). Macros, not lambdas: a lambda would not inherit the AVX2 target.
#define SWAP_LANES_TO_REGISTERS()                                             \
  for (unsigned a = 0; a < 3; ++a) {                                          \
    vt[a] = _mm256_load_pd(t[a]);                                             \
    vdelta[a] = _mm256_load_pd(t_delta[a]);                                   \
    vcur[a] = _mm256_load_si256(reinterpret_cast<const __m256i*>(cur[a]));    \
    vstep[a] = _mm256_load_si256(reinterpret_cast<const __m256i*>(step[a]));  \
    vend[a] = _mm256_load_si256(reinterpret_cast<const __m256i*>(to_end[a])); \
    vroom[a] = _mm256_load_si256(reinterpret_cast<const __m256i*>(room[a]));  \
  }                                                                           \
  vmax = _mm256_load_pd(max_t)
#define SWAP_LANES_TO_MEMORY()                                          \
  for (unsigned a = 0; a < 3; ++a) {                                    \
    _mm256_store_pd(t[a], vt[a]);                                       \
    _mm256_store_si256(reinterpret_cast<__m256i*>(cur[a]), vcur[a]);    \
    _mm256_store_si256(reinterpret_cast<__m256i*>(to_end[a]), vend[a]); \
    _mm256_store_si256(reinterpret_cast<__m256i*>(room[a]), vroom[a]);  \
  }
  SWAP_LANES_TO_REGISTERS();
  __m256i vmin[3], vnx, vnxy;
  if constexpr (!std::is_same_v<Grid, KeyVisits>) {
    for (unsigned a = 0; a < 3; ++a) vmin[a] = _mm256_set1_epi64x(grid.min[a]);
    vnx = _mm256_set1_epi64x(int64_t(grid.nx));
    vnxy = _mm256_set1_epi64x(int64_t(grid.nxy));
  }
  const __m256i zero = _mm256_setzero_si256();
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  while (live != 0) {
    // RayWalk::next, per lane.
    const __m256d x_before_y = _mm256_cmp_pd(vt[0], vt[1], _CMP_LT_OQ);
    const __m256d on_x = _mm256_and_pd(x_before_y, _mm256_cmp_pd(vt[0], vt[2], _CMP_LT_OQ));
    const __m256d on_y = _mm256_andnot_pd(x_before_y, _mm256_cmp_pd(vt[1], vt[2], _CMP_LT_OQ));
    const __m256d on_z = _mm256_andnot_pd(_mm256_or_pd(on_x, on_y), all);
    const __m256d on[3] = {on_x, on_y, on_z};
    __m256i ends = zero, rooms = zero;
    for (unsigned a = 0; a < 3; ++a) {
      const __m256i on_i = _mm256_castpd_si256(on[a]);  // -1 where this axis steps
      vcur[a] = _mm256_add_epi64(vcur[a], _mm256_and_si256(on_i, vstep[a]));
      vt[a] = _mm256_add_pd(vt[a], _mm256_and_pd(on[a], vdelta[a]));
      vend[a] = _mm256_add_epi64(vend[a], on_i);
      vroom[a] = _mm256_add_epi64(vroom[a], on_i);
      ends = _mm256_or_si256(ends, vend[a]);
      rooms = _mm256_or_si256(rooms, vroom[a]);
    }
    const __m256d t_min = _mm256_min_pd(_mm256_min_pd(vt[0], vt[1]), vt[2]);  // a < b ? a : b, as RayWalk
    const __m256i over = _mm256_or_si256(
        _mm256_or_si256(_mm256_cmpeq_epi64(ends, zero), _mm256_castpd_si256(_mm256_cmp_pd(t_min, vmax, _CMP_GT_OQ))),
        _mm256_cmpgt_epi64(zero, rooms));
    const unsigned done = unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(over))) & live;
    alignas(32) int64_t k64[3][4];
    for (unsigned a = 0; a < 3; ++a) _mm256_store_si256(reinterpret_cast<__m256i*>(k64[a]), vcur[a]);
    if constexpr (std::is_same_v<Grid, KeyVisits>) {
      for (unsigned j = 0, going = live & ~done; going != 0; ++j, going >>= 1) {
        if (going & 1) {
          const int k[3] = {int(k64[0][j]), int(k64[1][j]), int(k64[2][j])};
          visit(k);
        }
      }
    } else {
      // BlockGrid::index and BlockGrid::bit, per lane: bits 0 and 1 of the key make the bit
      // within the word, bit 2 the block within its tile (the grid's first block is even, so
      // this is the bit of the block's offset too).
      const __m256i tile_x = _mm256_srli_epi64(_mm256_sub_epi64(_mm256_srli_epi64(vcur[0], 2), vmin[0]), 1);
      const __m256i tile_y = _mm256_srli_epi64(_mm256_sub_epi64(_mm256_srli_epi64(vcur[1], 2), vmin[1]), 1);
      const __m256i tile_z = _mm256_srli_epi64(_mm256_sub_epi64(_mm256_srli_epi64(vcur[2], 2), vmin[2]), 1);
      const __m256i tile =
          _mm256_add_epi64(tile_x, _mm256_add_epi64(_mm256_mul_epu32(tile_y, vnx), _mm256_mul_epu32(tile_z, vnxy)));
      const __m256i word = _mm256_or_si256(_mm256_slli_epi64(tile, 3), interleavedKeyBits<2>(vcur));
      const __m256i bit =
          _mm256_or_si256(interleavedKeyBits<0>(vcur), _mm256_slli_epi64(interleavedKeyBits<1>(vcur), 3));
      alignas(32) uint64_t words[4], masks[4];
      _mm256_store_si256(reinterpret_cast<__m256i*>(words), word);
      _mm256_store_si256(reinterpret_cast<__m256i*>(masks), _mm256_sllv_epi64(_mm256_set1_epi64x(1), bit));
      for (unsigned j = 0, going = live & ~done; going != 0; ++j, going >>= 1) {
        if (going & 1) {
          const int k[3] = {int(k64[0][j]), int(k64[1][j]), int(k64[2][j])};
          visit(words[j], masks[j], k);
        }
      }
    }
    if (done != 0) {
      SWAP_LANES_TO_MEMORY();
      for (unsigned j = 0; j < 4; ++j) {
        if ((done >> j) & 1) live = (live & ~(1u << j)) | (unsigned(load(j)) << j);
      }
      SWAP_LANES_TO_REGISTERS();
    }
  }
#undef SWAP_LANES_TO_REGISTERS
#undef SWAP_LANES_TO_MEMORY
}
#endif

}  // namespace

/// Clip box of one scan: the map's key box cut to the scan's extent.
struct Integrator::ScratchBox {
  int min[3];
  int max[3];

  bool contains(const int k[3]) const {
    return k[0] >= min[0] && k[0] <= max[0] && k[1] >= min[1] && k[1] <= max[1] && k[2] >= min[2] &&
           k[2] <= max[2];
  }
};

/// The scratch box in 4x4x4 voxel blocks, one 64-bit word per block. A voxel's bit in its word
/// is its Morton code within the block and a block's own Morton code is the voxel code's upper
/// bits, so sorting the touched blocks and reading their bits in order yields the scan's voxels
/// in Morton order without sorting the voxels. The words of 2x2x2 blocks share a cache line (an
/// 8x8x8-voxel cube): a ray in any direction crosses few lines, where a row-major layout would
/// start a new line at every fourth voxel along y or z.
struct Integrator::BlockGrid {
  int min[3];          // block coordinates (key >> 2) of the first tile's first block: even
  uint64_t nx = 0;     // tiles along x
  uint64_t nxy = 0;    // tiles in an xy layer
  uint64_t count = 0;  // words

  explicit BlockGrid(const ScratchBox& sb) {
    uint64_t n[3];
    for (int a = 0; a < 3; ++a) {
      min[a] = (sb.min[a] >> 3) << 1;
      n[a] = uint64_t((sb.max[a] >> 3) - (sb.min[a] >> 3) + 1);
    }
    nx = n[0];
    nxy = n[0] * n[1];
    count = nxy * n[2] * 8;
  }
  uint64_t index(const int k[3]) const { return indexOfBlockAt(k[0] >> 2, k[1] >> 2, k[2] >> 2); }
  uint64_t indexOfBlock(uint64_t block_code) const {
    return indexOfBlockAt(int(morton::compact3(block_code)), int(morton::compact3(block_code >> 1)),
                          int(morton::compact3(block_code >> 2)));
  }
  uint64_t indexOfBlockAt(int bx, int by, int bz) const {
    bx -= min[0];
    by -= min[1];
    bz -= min[2];
    const uint64_t tile = uint64_t(bx >> 1) + nx * uint64_t(by >> 1) + nxy * uint64_t(bz >> 1);
    return (tile << 3) | unsigned((bx & 1) | ((by & 1) << 1) | ((bz & 1) << 2));
  }
  static uint64_t blockCode(const int k[3]) {
    return morton::spread3(unsigned(k[0]) >> 2) | (morton::spread3(unsigned(k[1]) >> 2) << 1) |
           (morton::spread3(unsigned(k[2]) >> 2) << 2);
  }
  static unsigned bit(const int k[3]) {
    const auto spread2 = [](int v) { return unsigned((v & 1) | ((v & 2) << 2)); };
    return spread2(k[0] & 3) | (spread2(k[1] & 3) << 1) | (spread2(k[2] & 3) << 2);
  }
};

void IntegratorParams::validate() const {
  // num_threads is the config's `threads`; max_dense_voxels is not in the config.
  core::ParamCheck()
      .range("threads", num_threads, {1, 64})
      .rule("max_dense_voxels", max_dense_voxels >= 64, "must be >= 64")
      .done();
}

MapStatistics computeStatistics(const octomap::OcTree& tree, const KeyBox& box) {
  MapStatistics stats;
  const double res = tree.getResolution();
  stats.voxel_volume_m3 = res * res * res;
  if (tree.getRoot() != nullptr) {
    for (auto it = tree.begin_leafs_bbx(box.min, box.max), end = tree.end_leafs_bbx(); it != end; ++it) {
      const octomap::OcTreeKey first = it.getIndexKey();
      const int size = 1 << (kTreeDepth - it.getDepth());
      uint64_t overlap = 1;
      for (int i = 0; i < 3; ++i) {
        const int lo = std::max<int>(first[i], box.min[i]);
        const int hi = std::min<int>(int(first[i]) + size - 1, box.max[i]);
        overlap *= hi >= lo ? uint64_t(hi - lo + 1) : 0;
      }
      if (tree.isNodeOccupied(*it)) {
        stats.occupied_voxels += overlap;
      } else {
        stats.free_voxels += overlap;
      }
    }
  }
  stats.unknown_voxels = box.voxelCount() - stats.free_voxels - stats.occupied_voxels;
  return stats;
}

void radixSort(std::vector<uint64_t>& codes, std::vector<uint64_t>& buffer) {
  const size_t n = codes.size();
  if (n < 2) return;
  if (n < 512) {
    std::sort(codes.begin(), codes.end());
    return;
  }
  constexpr unsigned kBits = 11;  // 2048 buckets: histogram stays in L1
  constexpr uint64_t kMask = (uint64_t(1) << kBits) - 1;
  uint64_t varying = 0;
  for (uint64_t c : codes) varying |= c ^ codes[0];
  buffer.resize(n);
  std::vector<size_t> count(size_t(1) << kBits);
  for (unsigned shift = 0; shift < 64; shift += kBits) {
    if (((varying >> shift) & kMask) == 0) continue;  // digit equal everywhere: pass would be a no-op
    std::fill(count.begin(), count.end(), 0);
    for (uint64_t c : codes) ++count[(c >> shift) & kMask];
    size_t sum = 0;
    for (size_t& c : count) {
      const size_t here = c;
      c = sum;
      sum += here;
    }
    for (uint64_t c : codes) buffer[count[(c >> shift) & kMask]++] = c;
    codes.swap(buffer);
  }
}

Integrator::Integrator(octomap::OcTree& tree, const Bounds& bounds, IntegratorParams params)
    : Integrator(tree, keyBoxOf(tree, bounds), params) {}

Integrator::Integrator(octomap::OcTree& tree, const KeyBox& box, IntegratorParams params)
    : tree_(tree), box_(box), params_(params) {
  params_.validate();
#ifdef SWAP_FOUR_WIDE_CAST
  four_wide_ = params_.four_wide_cast && __builtin_cpu_supports("avx2");
#endif
  for (int i = 0; i < 3; ++i) {
    if (box_.min[i] > box_.max[i]) throw MappingError("mapping key box is inverted");
  }
  if (tree_.getTreeDepth() != kTreeDepth) throw MappingError("mapping integrator needs a depth-16 OcTree");
  hit_log_ = tree_.getProbHitLog();
  miss_log_ = tree_.getProbMissLog();
  clamp_min_ = tree_.getClampingThresMinLog();
  clamp_max_ = tree_.getClampingThresMaxLog();
  if (!(hit_log_ > 0.0f) || !(miss_log_ < 0.0f)) {
    throw MappingError("mapping integrator needs prob_hit > 0.5 and prob_miss < 0.5");
  }
  recomputeStatistics();
}

void Integrator::recomputeStatistics() { stats_ = computeStatistics(tree_, box_); }

IntegrationResult Integrator::integrate(const ValidatedCloud& cloud) {
  IntegrationResult result;
  octomap::OcTreeKey origin_key;
  if (!inKeyExtent(tree_, cloud.origin) || !tree_.coordToKeyChecked(cloud.origin, origin_key) ||
      !box_.contains(origin_key) || cloud.rayCount() == 0) {
    return result;
  }
  castRays(cloud, origin_key, result);
  applyUpdates(result);
  return result;
}

void Integrator::castRays(const ValidatedCloud& cloud, const octomap::OcTreeKey& origin_key,
                          IntegrationResult& result) {
  const auto cast_start = Clock::now();
  const size_t num_rays = cloud.rayCount();

  // End keys, and the scratch box: bounding box of origin and ends (+1 voxel for DDA rounding),
  // clipped to the map's key box.
  end_keys_.resize(num_rays);
  std::vector<uint8_t>& valid = valid_;
  valid.assign(num_rays, 0);
  int lo[3] = {origin_key[0], origin_key[1], origin_key[2]};
  int hi[3] = {origin_key[0], origin_key[1], origin_key[2]};
  for (size_t i = 0; i < num_rays; ++i) {
    const octomap::point3d& p = cloud.rayEnd(i);
    if (!inKeyExtent(tree_, p) || !tree_.coordToKeyChecked(p, end_keys_[i])) {
      ++result.rays_out_of_key_range;  // stock computeRayKeys fails and skips these too
      continue;
    }
    valid[i] = 1;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min<int>(lo[a], end_keys_[i][a]);
      hi[a] = std::max<int>(hi[a], end_keys_[i][a]);
    }
  }
  result.rays = num_rays - result.rays_out_of_key_range;
  ScratchBox sb;
  for (int a = 0; a < 3; ++a) {
    sb.min[a] = std::max<int>(lo[a] - 1, box_.min[a]);
    sb.max[a] = std::min<int>(hi[a] + 1, box_.max[a]);
  }
  const BlockGrid grid(sb);
  const unsigned threads = num_rays >= 4 * kRayChunk ? params_.num_threads : 1;
  if (grid.count * 64 <= params_.max_dense_voxels) {
    castDense(cloud, origin_key, sb, grid, threads, cast_start, result);
  } else {
    castSparse(cloud, origin_key, sb, threads, cast_start, result);
  }
}

template <class Worker>
void Integrator::runRayWorkers(size_t num_rays, unsigned threads, Worker&& cast_rays) {
  std::atomic<size_t> next_chunk{0};
  const auto worker = [&](unsigned t) {
    while (true) {
      const size_t begin = next_chunk.fetch_add(kRayChunk);
      if (begin >= num_rays) break;
      cast_rays(t, begin, std::min(num_rays, begin + kRayChunk));
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
}

template <class Grid, class Visit>
void Integrator::castRange(const ValidatedCloud& cloud, const octomap::OcTreeKey& origin_key, const ScratchBox& sb,
                           const Grid& grid, size_t begin, size_t end, Visit&& visit) const {
#ifdef SWAP_FOUR_WIDE_CAST
  if (four_wide_) {
    size_t next = begin;
    castFourWide(
        grid,
        [&](RayWalk& walk) {
          while (next < end) {
            const size_t i = next++;
            if (valid_[i] && walk.start(tree_, cloud.origin, origin_key, cloud.rayEnd(i), end_keys_[i], sb))
              return true;
          }
          return false;
        },
        visit);
    return;
  }
#endif
  for (size_t i = begin; i < end; ++i) {
    if (valid_[i]) {
      castRay(tree_, cloud.origin, origin_key, cloud.rayEnd(i), end_keys_[i], sb,
              [&](const int k[3]) { visitKey(grid, k, visit); });
    }
  }
}

void Integrator::castDense(const ValidatedCloud& cloud, const octomap::OcTreeKey& origin_key, const ScratchBox& sb,
                           const BlockGrid& grid, unsigned threads, TimePoint cast_start,
                           IntegrationResult& result) {
  const size_t num_hits = cloud.hits.size();
  const size_t num_rays = cloud.rayCount();
  const size_t words = size_t(grid.count);
  if (block_bits_.size() < threads + 1) block_bits_.resize(threads + 1);
  if (touched_.size() < threads + 1) touched_.resize(threads + 1);
  for (unsigned t = 0; t <= threads; ++t) {
    // Grow, or recover from a scan that threw before clearing its bits.
    if (block_bits_[t].size() < words || bits_dirty_) block_bits_[t].assign(std::max(words, block_bits_[t].size()), 0);
    touched_[t].clear();
  }
  bits_dirty_ = true;

  // Occupied end points first (set 0 = occupied, sets 1.. = free per thread): "occupied wins"
  // means free rays must skip them.
  uint64_t* occupied = block_bits_[0].data();
  size_t num_occupied = 0;
  for (size_t i = 0; i < num_hits; ++i) {
    if (!valid_[i]) continue;
    const int k[3] = {end_keys_[i][0], end_keys_[i][1], end_keys_[i][2]};
    if (!sb.contains(k)) continue;  // outside the bounds: the ray is clipped, no occupied end
    uint64_t& word = occupied[grid.index(k)];
    const uint64_t mask = uint64_t(1) << BlockGrid::bit(k);
    if (word & mask) continue;
    if (word == 0) touched_[0].push_back(BlockGrid::blockCode(k));
    word |= mask;
    ++num_occupied;
  }

  // Free space: each thread marks its own bitset (no atomics) and lists the blocks it touched
  // first; a voxel two threads both reach, or that is also an occupied end, is merged below
  // (occupied wins there, so a ray need not read the occupied set).
  runRayWorkers(num_rays, threads, [&](unsigned t, size_t begin, size_t end) {
    uint64_t* bits = block_bits_[t + 1].data();
    std::vector<uint64_t>& touched = touched_[t + 1];
    const BlockGrid g = grid;  // a local: the stores to bits cannot alias it, so it stays in registers
    castRange(cloud, origin_key, sb, g, begin, end, [&](uint64_t b, uint64_t mask, const int k[3]) {
      // Store without testing the bit first: whether a voxel is new is as good as random where
      // rays thin out, and a branch on it would mispredict there.
      const uint64_t word = bits[b];
      if (word == 0) touched.push_back(BlockGrid::blockCode(k));
      bits[b] = word | mask;
    });
  });
  result.cast_ms = msSince(cast_start);

  // Sorting the touched blocks' Morton codes sorts the scan: within a block the bit index is the
  // voxel's Morton code. Emit each block's voxels in bit order and clear its words.
  const auto merge_start = Clock::now();
  std::vector<uint64_t>& blocks = sort_buffer_;
  blocks.clear();
  for (unsigned t = 0; t <= threads; ++t) blocks.insert(blocks.end(), touched_[t].begin(), touched_[t].end());
  radixSort(blocks, updates_);
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  updates_.clear();
  for (const uint64_t block_code : blocks) {
    const uint64_t b = grid.indexOfBlock(block_code);
    const uint64_t occupied_word = occupied[b];
    uint64_t all = occupied_word;
    occupied[b] = 0;
    for (unsigned t = 1; t <= threads; ++t) {
      all |= block_bits_[t][b];
      block_bits_[t][b] = 0;
    }
    const uint64_t base = block_code << 6;
    for (; all != 0; all &= all - 1) {
      const unsigned bit = unsigned(__builtin_ctzll(all));
      updates_.push_back(((base | bit) << 1) | ((occupied_word >> bit) & 1));
    }
  }
  bits_dirty_ = false;
  result.sort_ms = msSince(merge_start);
  result.occupied_updates = num_occupied;
  result.free_updates = updates_.size() - num_occupied;
}

void Integrator::castSparse(const ValidatedCloud& cloud, const octomap::OcTreeKey& origin_key, const ScratchBox& sb,
                            unsigned threads, TimePoint cast_start, IntegrationResult& result) {
  const size_t num_hits = cloud.hits.size();
  const size_t num_rays = cloud.rayCount();
  std::vector<uint64_t>& occupied = occupied_codes_;
  occupied.clear();
  for (size_t i = 0; i < num_hits; ++i) {
    if (!valid_[i]) continue;
    const int k[3] = {end_keys_[i][0], end_keys_[i][1], end_keys_[i][2]};
    if (sb.contains(k)) occupied.push_back(codeOf(k, true));
  }
  radixSort(occupied, sort_buffer_);
  occupied.erase(std::unique(occupied.begin(), occupied.end()), occupied.end());
  const size_t num_occupied = occupied.size();

  // Every thread lists the free voxels of its rays, sorted and unique.
  if (thread_lists_.size() < threads) thread_lists_.resize(threads);
  for (unsigned t = 0; t < threads; ++t) thread_lists_[t].clear();
  runRayWorkers(num_rays, threads, [&](unsigned t, size_t begin, size_t end) {
    std::vector<uint64_t>& list = thread_lists_[t];
    castRange(cloud, origin_key, sb, KeyVisits{}, begin, end,
              [&](const int k[3]) { list.push_back(codeOf(k, false)); });
  });
  for (unsigned t = 0; t < threads; ++t) {
    radixSort(thread_lists_[t], sort_buffer_);
    thread_lists_[t].erase(std::unique(thread_lists_[t].begin(), thread_lists_[t].end()), thread_lists_[t].end());
  }
  result.cast_ms = msSince(cast_start);

  // Merge; lists may repeat voxels across threads and hold occupied ends as free: a free code
  // (m << 1) sorts right before its occupied twin (m << 1 | 1).
  const auto merge_start = Clock::now();
  std::vector<uint64_t>& merged = updates_;
  merged = occupied;
  for (unsigned t = 0; t < threads; ++t) {
    sort_buffer_.resize(merged.size() + thread_lists_[t].size());
    std::merge(merged.begin(), merged.end(), thread_lists_[t].begin(), thread_lists_[t].end(), sort_buffer_.begin());
    merged.swap(sort_buffer_);
  }
  merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
  size_t out = 0;
  for (size_t i = 0; i < merged.size(); ++i) {
    const bool shadowed = (merged[i] & 1) == 0 && i + 1 < merged.size() && merged[i + 1] == (merged[i] | 1);
    if (!shadowed) merged[out++] = merged[i];
  }
  merged.resize(out);
  result.sort_ms = msSince(merge_start);
  result.occupied_updates = num_occupied;
  result.free_updates = updates_.size() - num_occupied;
}

/// Per-thread results of the tree pass, merged on the calling thread.
struct Integrator::UpdateContext {
  long node_delta = 0;                  // nodes created minus deleted (for tree_size)
  int64_t class_delta[3] = {0, 0, 0};   // per VoxelClass, finest voxels
  ChangedVoxel* changed = nullptr;       // next free change slot, null if changes are not recorded
  size_t whole_node_updates = 0;         // updates applied to a whole node at once
};

/// One subtree below the parallel pass's cut: its updates, its node and its change slots.
struct Integrator::UpdateTask {
  const uint64_t* begin;
  const uint64_t* end;
  octomap::OcTreeNode* node;
  bool created;
  ChangedVoxel* changed_begin;  // the task's change slots (null: changes not recorded)
  ChangedVoxel* changed_end;    // after its last change
};

namespace {

/// End of the run of sorted codes from `p` that share `*p`'s bits from `shift` up (one subtree).
/// Deep in the tree runs are short and scanned; long runs near the root are found by doubling
/// and bisection, so a tree level costs O(subtrees log n) rather than O(n) comparisons.
inline const uint64_t* subtreeEnd(const uint64_t* p, const uint64_t* end, unsigned shift) {
  const uint64_t prefix = *p >> shift;
  const auto inside = [&](uint64_t code) { return (code >> shift) == prefix; };
  for (unsigned i = 0; i < 16; ++i) {
    if (++p == end || !inside(*p)) return p;
  }
  size_t step = 16;
  const uint64_t* last_inside = p;  // *p is inside
  while (true) {
    const uint64_t* probe = size_t(end - last_inside) > step ? last_inside + step : end;
    if (probe == end || !inside(*probe)) return std::partition_point(last_inside + 1, probe, inside);
    last_inside = probe;
    step *= 2;
  }
}

/// Smallest depth (1..12) at which the sorted codes fall into at least `min_groups` subtrees,
/// from one pass over adjacent pairs (the depth at which two neighbours part ways).
unsigned splitDepth(const std::vector<uint64_t>& codes, size_t min_groups) {
  constexpr unsigned kMaxSplit = 12;
  size_t parting[kTreeDepth] = {};
  for (size_t i = 1; i < codes.size(); ++i) {
    const uint64_t diff = (codes[i] ^ codes[i - 1]) >> 1;
    if (diff == 0) continue;
    const unsigned high_bit = 63u - unsigned(__builtin_clzll(diff));
    ++parting[kTreeDepth - 1 - high_bit / 3];
  }
  size_t groups = 1;
  for (unsigned depth = 1; depth <= kMaxSplit; ++depth) {
    groups += parting[depth - 1];
    if (groups >= min_groups) return depth;
  }
  return kMaxSplit;
}

}  // namespace

std::size_t heapReserveFor(const Bounds& bounds, double resolution) {
  const octomap::point3d size = bounds.max - bounds.min;
  const double voxels = double(size.x()) * size.y() * size.z() / (resolution * resolution * resolution);
  return std::size_t(std::clamp(64.0 * voxels, 0.0, double(std::size_t(1) << 30)));
}

void Integrator::applyUpdates(IntegrationResult& result) {
  if (updates_.empty()) return;
  const auto t0 = Clock::now();
  // Each update changes at most one voxel class, so the changes of the updates [i, j) fit in
  // slots [1 + i, 1 + j) (slot 0: the root's first update below): threads write without growing.
  const size_t n = updates_.size();
  ChangedVoxel* slots = nullptr;
  if (params_.record_changes) {
    if (change_slots_.size() < n + 1) change_slots_.resize(n + 1);
    slots = change_slots_.data();
  }
  ChangedVoxel* first_change = slots;
  if (tree_.getRoot() == nullptr) first_change = applyFirstToEmptyTree(slots);

  UpdateContext main_ctx;
  if (slots) result.changed.assign(slots, first_change);
  main_ctx.changed = slots ? slots + 1 : nullptr;
  const unsigned threads = n >= params_.min_parallel_updates ? params_.num_threads : 1;
  if (threads == 1) {
    updateRecurs(tree_.getRoot(), 0, false, updates_.data(), updates_.data() + n, main_ctx);
    if (slots) result.changed.insert(result.changed.end(), slots + 1, main_ctx.changed);
  } else {
    applyInParallel(threads, slots, main_ctx, result);
  }
  map::detail::commitNodeDelta(tree_, main_ctx.node_delta);
  stats_.unknown_voxels = uint64_t(int64_t(stats_.unknown_voxels) + main_ctx.class_delta[0]);
  stats_.free_voxels = uint64_t(int64_t(stats_.free_voxels) + main_ctx.class_delta[1]);
  stats_.occupied_voxels = uint64_t(int64_t(stats_.occupied_voxels) + main_ctx.class_delta[2]);
  presets_code_ = ~uint64_t(0);
  result.whole_node_updates = main_ctx.whole_node_updates;
  result.update_ms = msSince(t0);
}

ChangedVoxel* Integrator::applyFirstToEmptyTree(ChangedVoxel* slot) {
  // OctoMap creates its root only inside its own update calls: apply the first update that way
  // (lazily; the pass fixes the inner nodes) and skip it in the pass.
  const uint64_t first = updates_.front();
  const octomap::OcTreeKey key = morton::decode(first >> 1);
  octomap::OcTreeNode* leaf = tree_.updateNode(key, (first & 1) ? hit_log_ : miss_log_, true);
  const VoxelClass after = classOf(tree_, leaf);
  --stats_.unknown_voxels;
  ++(after == VoxelClass::kOccupied ? stats_.occupied_voxels : stats_.free_voxels);
  if (slot) *slot++ = {key, VoxelClass::kUnknown, after, leaf->getLogOdds()};
  presets_code_ = first;
  return slot;
}

void Integrator::applyInParallel(unsigned threads, ChangedVoxel* slots, UpdateContext& main_ctx,
                                 IntegrationResult& result) {
  // Cut the tree at a depth with enough subtrees, build the paths down to the cut on this
  // thread, let the threads update whole subtrees (dynamic scheduling), then prune / refresh the
  // levels above the cut here.
  const unsigned cut = splitDepth(updates_, size_t(threads) * 32);
  std::vector<UpdateTask> tasks = tasksBelowCut(cut, slots, main_ctx);
  const std::vector<UpdateContext> contexts = runUpdateTasks(tasks, cut, threads);
  refreshAbove(tree_.getRoot(), 0, cut, updates_.data(), updates_.data() + updates_.size(), main_ctx);
  for (const UpdateContext& ctx : contexts) {
    main_ctx.node_delta += ctx.node_delta;
    for (int c = 0; c < 3; ++c) main_ctx.class_delta[c] += ctx.class_delta[c];
    main_ctx.whole_node_updates += ctx.whole_node_updates;
  }
  if (slots) {
    size_t total = result.changed.size();
    for (const UpdateTask& task : tasks) total += size_t(task.changed_end - task.changed_begin);
    result.changed.reserve(total);
    for (const UpdateTask& task : tasks) {
      result.changed.insert(result.changed.end(), task.changed_begin, task.changed_end);
    }
  }
}

std::vector<Integrator::UpdateTask> Integrator::tasksBelowCut(unsigned cut, ChangedVoxel* slots,
                                                              UpdateContext& main_ctx) {
  std::vector<UpdateTask> tasks;
  const unsigned cut_shift = 3 * (kTreeDepth - cut) + 1;
  for (const uint64_t *p = updates_.data(), *end = p + updates_.size(); p != end;) {
    const uint64_t* q = subtreeEnd(p, end, cut_shift);
    octomap::OcTreeNode* node = tree_.getRoot();
    bool created = false;
    for (unsigned depth = 0; depth < cut; ++depth) {
      const unsigned pos = unsigned(*p >> (3 * (kTreeDepth - 1 - depth) + 1)) & 7u;
      if (!tree_.nodeChildExists(node, pos)) {
        if (!created && !tree_.nodeHasChildren(node)) {
          // Pruned: expand (re-pruned below if nothing changes, so the end state is stock's).
          map::detail::expand(node, main_ctx.node_delta);
        } else {
          map::detail::createChild(node, pos, main_ctx.node_delta);
          node = tree_.getNodeChild(node, pos);
          created = true;
          continue;
        }
      }
      node = tree_.getNodeChild(node, pos);
      created = false;
    }
    tasks.push_back({p, q, node, created, slots ? slots + 1 + (p - updates_.data()) : nullptr, nullptr});
    p = q;
  }
  return tasks;
}

std::vector<Integrator::UpdateContext> Integrator::runUpdateTasks(std::vector<UpdateTask>& tasks, unsigned cut,
                                                                  unsigned threads) {
  std::atomic<size_t> next_task{0};
  std::vector<UpdateContext> contexts(threads);
  const auto worker = [&](unsigned t) {
    UpdateContext& ctx = contexts[t];
    for (size_t i = next_task.fetch_add(1); i < tasks.size(); i = next_task.fetch_add(1)) {
      UpdateTask& task = tasks[i];
      ctx.changed = task.changed_begin;
      updateRecurs(task.node, cut, task.created, task.begin, task.end, ctx);
      task.changed_end = ctx.changed;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
  return contexts;
}

void Integrator::refreshAbove(octomap::OcTreeNode* node, unsigned depth, unsigned cut, const uint64_t* begin,
                              const uint64_t* end, UpdateContext& ctx) {
  if (depth == cut) return;  // done by a worker
  const unsigned shift = 3 * (kTreeDepth - 1 - depth) + 1;
  for (const uint64_t* p = begin; p != end;) {
    const unsigned pos = unsigned(*p >> shift) & 7u;
    const uint64_t* q = subtreeEnd(p, end, shift);
    refreshAbove(tree_.getNodeChild(node, pos), depth + 1, cut, p, q, ctx);
    p = q;
  }
  if (!map::detail::prune(tree_, node, ctx.node_delta)) node->updateOccupancyChildren();
}

bool Integrator::updateRecurs(octomap::OcTreeNode* node, unsigned depth, bool node_created, const uint64_t* begin,
                              const uint64_t* end, UpdateContext& ctx) {
  // Inner nodes only (depth < kTreeDepth): a leaf parent applies its leaves' updates itself, below.
  if ((node_created || !tree_.nodeHasChildren(node)) && coversUniformly(depth, begin, end)) {
    // Every voxel below a new or pruned node gets the same update: the leaves stock would
    // create would all end equal and be pruned back into this node, so update it in place.
    ctx.whole_node_updates += size_t(end - begin);
    return applyToNode(node, node_created, begin, end, ctx);
  }
  bool modified = node_created;
  if (!node_created && !tree_.nodeHasChildren(node)) {
    // A pruned node standing for all voxels below it. Stock skips updates towards a bound the
    // value already sits at; if all updates here are such, nothing changes.
    const float value = node->getLogOdds();
    bool unchanged = value <= clamp_min_ || value >= clamp_max_;
    for (const uint64_t* p = begin; unchanged && p != end; ++p) {
      unchanged = (*p & 1) ? value >= clamp_max_ : value <= clamp_min_;
    }
    if (unchanged) return false;
    map::detail::expand(node, ctx.node_delta);
    modified = true;
  }
  if (depth + 1 == kTreeDepth) {
    // The children are leaves, one per code: no runs to find and no call per leaf.
    for (const uint64_t* p = begin; p != end; ++p) {
      const unsigned pos = unsigned(*p >> 1) & 7u;
      if (!tree_.nodeChildExists(node, pos)) {
        applyToNode(map::detail::createChild(node, pos, ctx.node_delta), true, p, p + 1, ctx);
        modified = true;
      } else if (*p != presets_code_) {
        modified |= applyToNode(tree_.getNodeChild(node, pos), false, p, p + 1, ctx);
      } else {
        modified = true;  // applied lazily while creating the root: its inner nodes are ours to update
      }
    }
  } else {
    const unsigned shift = 3 * (kTreeDepth - 1 - depth) + 1;
    for (const uint64_t* p = begin; p != end;) {
      const unsigned pos = unsigned(*p >> shift) & 7u;
      const uint64_t* q = subtreeEnd(p, end, shift);
      octomap::OcTreeNode* child;
      bool child_created = false;
      if (tree_.nodeChildExists(node, pos)) {
        child = tree_.getNodeChild(node, pos);
      } else {
        child = map::detail::createChild(node, pos, ctx.node_delta);
        child_created = true;
      }
      modified |= updateRecurs(child, depth + 1, child_created, p, q, ctx);
      p = q;
    }
  }
  // Same end state as stock's per-update "prune, else update from children" on the way up. A
  // node nothing below has changed in stays as it is: it is already pruned, or holds the
  // maximum of its children, as every update left it (the tree is consistent between scans).
  if (!modified) return false;
  if (!map::detail::prune(tree_, node, ctx.node_delta)) node->updateOccupancyChildren();
  return true;
}

bool Integrator::coversUniformly(unsigned depth, const uint64_t* begin, const uint64_t* end) const {
  // Codes are unique, so as many codes as voxels below the node means all of them.
  if (uint64_t(end - begin) != uint64_t(1) << (3 * (kTreeDepth - depth))) return false;
  const uint64_t occupied = *begin & 1;
  for (const uint64_t* p = begin; p != end; ++p) {
    if ((*p & 1) != occupied || *p == presets_code_) return false;
  }
  return true;
}

bool Integrator::applyToNode(octomap::OcTreeNode* node, bool node_created, const uint64_t* begin, const uint64_t* end,
                             UpdateContext& ctx) {
  const bool occupied = (*begin & 1) != 0;
  const VoxelClass before = node_created ? VoxelClass::kUnknown : classOf(tree_, node);
  if (!node_created) {
    const float value = node->getLogOdds();
    if (occupied ? value >= clamp_max_ : value <= clamp_min_) return false;  // clamped: no change
    if (!occupied && params_.keep_occupied && before == VoxelClass::kOccupied) return false;
  }
  tree_.updateNodeLogOdds(node, occupied ? hit_log_ : miss_log_);
  const VoxelClass after = classOf(tree_, node);
  if (before == after) return true;
  const int64_t voxels = end - begin;
  ctx.class_delta[int(before)] -= voxels;
  ctx.class_delta[int(after)] += voxels;
  if (!ctx.changed) return true;
  const float log_odds = node->getLogOdds();
  for (const uint64_t* p = begin; p != end; ++p) *ctx.changed++ = {morton::decode(*p >> 1), before, after, log_odds};
  return true;
}

void discretizeEndpoints(ValidatedCloud& cloud, const octomap::OcTree& tree) {
  std::vector<uint64_t> packed, buffer;
  auto dedupe = [&](std::vector<octomap::point3d>& points, std::vector<int32_t>* ids) {
    // The first point (by index) of each voxel is kept, in the voxels' Morton order. The 48-bit
    // voxel code with the index below it sorts as one word (radix) where the index fits 16 bits.
    std::vector<uint32_t> first;
    if (points.size() <= (size_t(1) << 16)) {
      packed.clear();
      for (uint32_t i = 0; i < points.size(); ++i) {
        octomap::OcTreeKey k;
        if (tree.coordToKeyChecked(points[i], k)) packed.push_back((morton::encode(k) << 16) | i);
      }
      radixSort(packed, buffer);
      for (size_t j = 0; j < packed.size(); ++j) {
        if (j == 0 || (packed[j] >> 16) != (packed[j - 1] >> 16)) first.push_back(uint32_t(packed[j] & 0xFFFF));
      }
    } else {
      std::vector<std::pair<uint64_t, uint32_t>> keyed;
      keyed.reserve(points.size());
      for (uint32_t i = 0; i < points.size(); ++i) {
        octomap::OcTreeKey k;
        if (tree.coordToKeyChecked(points[i], k)) keyed.emplace_back(morton::encode(k), i);
      }
      std::sort(keyed.begin(), keyed.end());
      for (size_t j = 0; j < keyed.size(); ++j) {
        if (j == 0 || keyed[j].first != keyed[j - 1].first) first.push_back(keyed[j].second);
      }
    }
    std::vector<octomap::point3d> kept;
    std::vector<int32_t> kept_ids;
    kept.reserve(first.size());
    for (const uint32_t i : first) {
      kept.push_back(points[i]);
      if (ids) kept_ids.push_back((*ids)[i]);
    }
    points.swap(kept);
    if (ids) ids->swap(kept_ids);
  };
  dedupe(cloud.hits, cloud.hit_semantic_ids.size() == cloud.hits.size() ? &cloud.hit_semantic_ids : nullptr);
  dedupe(cloud.max_range_ends, nullptr);
}

map::MapDelta deltaFromChanges(const std::vector<ChangedVoxel>& changes, double resolution) {
  map::MapDelta delta;
  delta.resolution = resolution;
  delta.voxels.reserve(changes.size());
  for (const ChangedVoxel& c : changes) delta.voxels.push_back({c.key, c.after, c.log_odds});
  return delta;
}

}  // namespace swap::mapping
