// libFuzzer target: arbitrary bytes -> sensor cloud (origin, points incl. NaN/inf/huge, flags) ->
// CloudFilter -> Integrator on a small bounded tree, with invariants checked after each scan; the
// first byte's low bit switches to the decoders (deltas, snapshots) that read network/disk bytes.
//
//   clang++ -fsanitize=fuzzer,address,undefined ... (see run_fuzz.sh)
#include "mapping/cloud_filter.hpp"
#include "mapping/integrator.hpp"
#include "map/map_codec.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using namespace swap::mapping;
using namespace swap::map;

[[noreturn]] void invariantBroken(const char* what) {
  std::fprintf(stderr, "mapping fuzz: invariant broken: %s\n", what);
  std::abort();
}

class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t remaining() const { return size_ - pos_; }
  uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  float f32() {
    uint8_t b[4] = {u8(), u8(), u8(), u8()};
    // Half the values are small coordinates around the 8 x 8 x 5 m bounds (so clouds get
    // accepted and rays cast), half raw bits: NaN, inf, huge, denormal, negative zero.
    if ((b[3] & 0x80) == 0) return float(int16_t(uint16_t(b[0] | (b[1] << 8)))) * 1.5e-4f;
    float v;
    std::memcpy(&v, b, sizeof(v));
    return v;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

void fuzzDecoders(const uint8_t* data, size_t size) {
  try {
    const MapDelta delta = decodeDelta(data, size);
    octomap::OcTree tree(delta.resolution);
    applyDelta(tree, delta);
    // Re-encoding a decoded delta must decode to the same voxels.
    const MapDelta again = decodeDelta(encodeDelta(delta, delta.values));
    if (again.voxels.size() != delta.voxels.size()) invariantBroken("delta re-encode size");
  } catch (const MapCodecError&) {
  }
  try {
    auto tree = readSnapshot(data, size);
    const auto copy = readSnapshot(writeSnapshot(*tree, SnapshotFormat::kFull));
    if (!(*copy == *tree)) invariantBroken("snapshot round trip");
  } catch (const MapCodecError&) {
  }
}

void fuzzCloud(Bytes& in) {
  static const double kResolutions[4] = {0.05, 0.1, 0.2, 0.5};
  const double resolution = kResolutions[in.u8() & 3];
  FilterParams fp;
  fp.bounds = Bounds{octomap::point3d(-4, -4, -2), octomap::point3d(4, 4, 3)};
  fp.max_range_m = 0.5 + double(in.u8()) * 0.2;
  fp.min_range_m = double(in.u8() & 7) * 0.05;
  fp.max_points = 2048;
  const CloudFilter filter(fp);
  octomap::OcTree tree(resolution);
  IntegratorParams ip;
  const uint8_t mode = in.u8();
  ip.num_threads = 1 + (mode & 1);
  ip.max_dense_voxels = (mode & 2) ? uint64_t(1) << 28 : 64;  // dense or sort+unique path
  ip.min_parallel_updates = (mode & 4) ? 1 : 65536;          // parallel tree pass even for tiny scans
  Integrator integrator(tree, fp.bounds, ip);
  const KeyBox box = integrator.keyBox();

  for (int scan = 0; scan < 3 && in.remaining() > 0; ++scan) {
    RawCloud raw;
    raw.origin = octomap::point3d(in.f32(), in.f32(), in.f32());
    const size_t n = size_t(in.u8()) * 8 + (in.u8() & 7);
    const bool with_flags = in.u8() & 1;
    for (size_t i = 0; i < n && in.remaining() > 0; ++i) {
      raw.points.emplace_back(in.f32(), in.f32(), in.f32());
      if (with_flags) raw.flags.push_back(in.u8() % 3);
      raw.semantic_ids.push_back(int32_t(i & 7));
    }
    if (in.u8() == 0xFF && !raw.flags.empty()) raw.flags.pop_back();  // size mismatch

    const size_t nodes_before = tree.size();
    const MapStatistics stats_before = integrator.statistics();
    ValidatedCloud cloud;
    const FilterReport report = filter.filter(raw, cloud);
    const IntegrationResult result = integrator.integrate(cloud);
    if (!report.accepted()) {
      if (cloud.rayCount() != 0 || result.rays != 0) invariantBroken("rejected cloud produced rays");
      if (tree.size() != nodes_before || !(integrator.statistics() == stats_before)) {
        invariantBroken("rejected cloud changed the map");
      }
      continue;
    }
    if (report.input_points != report.hits + report.max_range_rays + report.dropped()) {
      invariantBroken("filter report does not add up");
    }
    if (!(integrator.statistics() == computeStatistics(tree, box))) invariantBroken("incremental statistics");
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const octomap::OcTreeKey k = it.getIndexKey();
      const int s = (1 << (16 - it.getDepth())) - 1;
      if (!box.contains(k) || !box.contains(octomap::OcTreeKey(k[0] + s, k[1] + s, k[2] + s))) {
        invariantBroken("leaf outside the bounds");
      }
    }
    for (const ChangedVoxel& c : result.changed) {
      if (c.before == c.after || classAt(tree, c.key) != c.after) invariantBroken("changed voxel");
    }
  }
  // The map survives the codecs.
  const auto snapshot = readSnapshot(writeSnapshot(tree, SnapshotFormat::kFull));
  if (!(*snapshot == tree)) invariantBroken("snapshot of fuzzed map");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  if (data[0] & 1) {
    fuzzDecoders(data + 1, size - 1);
    return 0;
  }
  Bytes in(data + 1, size - 1);
  fuzzCloud(in);
  return 0;
}
