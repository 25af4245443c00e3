#include "mapping/mapping_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "core/block_pool.hpp"
#include "core/file.hpp"
#include "core/heap.hpp"
#include "core/params.hpp"
#include "core/world_bounds.hpp"
#include "map/map_codec.hpp"
#include "map/map_replica.hpp"
#include "sensor/range_sensor.hpp"

namespace swap::mapping {
using namespace swap::map;  // the map codec

namespace {

uint64_t readEpoch(const std::filesystem::path& file) {
  std::ifstream in(file);
  uint64_t e = 0;
  if (in >> e) return e;
  return 0;
}

void writeEpoch(const std::filesystem::path& file, uint64_t epoch) {
  core::writeFileAtomically(file.string(), std::to_string(epoch) + "\n");
}

octomap::point3d point(const std::vector<double>& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

/// [ns] A duration read in seconds (its range is StampGateParams::validate()'s): beyond int64 it
/// saturates, which is out of that range.
int64_t nanoseconds(const core::Config& c, const std::string& key) {
  constexpr double kMaxNs = 9.2e18;  // below 2^63
  return static_cast<int64_t>(std::clamp(c.getDouble(key) * 1e9, -kMaxNs, kMaxNs));
}

}  // namespace

MappingNodeParams MappingNodeParams::fromConfig(const core::Config& c) {
  MappingNodeParams p;
  p.resolution = c.getDouble("resolution", {0.01, 5});
  // The filter's, the stamp gate's and the integrator's ranges are their validate()'s, declared
  // once there and checked at the end.
  auto lo = c.getDoubles("bounds.min", 3);
  auto hi = c.getDoubles("bounds.max", 3);
  // The sensor's range: shorter returns are dropped, longer ones only clear free space.
  const auto sensor = sensor::loadRangeSensor(c);
  p.filter.max_range_m = sensor.max_range_m;
  p.filter.min_range_m = sensor.min_range_m;
  p.sensor = sensor.describe();
  p.filter.max_points = c.getCount("max_points");
  p.stamps.max_age_ns = nanoseconds(c, "stamps.max_age_s");
  p.stamps.reorder_tolerance_ns = nanoseconds(c, "stamps.reorder_tolerance_s");
  p.stamps.max_future_ns = nanoseconds(c, "stamps.max_future_s");
  p.integrator.num_threads = c.getCount("threads");
  p.discretize_endpoints = c.getBool("discretize_endpoints");
  p.integrator.keep_occupied = c.getBool("keep_occupied");
  p.snapshot_period_s = c.getDouble("snapshot_period_s", {0.1, 3600});
  p.persist_period_s = c.getDouble("persist_period_s", {0.1, 3600});
  p.state_dir = c.getString("state_dir", "");
  p.export_bt = c.getString("export_bt", "");
  if (const auto world = c.getString("bounds_world", ""); !world.empty()) {
    const auto b = core::worldFileBounds(world);  // the simulated world's exploration bounds
    lo = {b.min.x(), b.min.y(), b.min.z()};
    hi = {b.max.x(), b.max.y(), b.max.z()};
  }
  if (lo.size() != 3 || hi.size() != 3) c.fail("bounds", "bounds.min and bounds.max need 3 numbers each");
  p.filter.bounds = {point(lo), point(hi)};
  core::validateConfig(c, [&] { p.filter.validate(); });
  core::validateConfig(c, [&] { p.stamps.validate(); }, "stamps.");
  core::validateConfig(c, [&] { p.integrator.validate(); });
  p.block_pool = c.getBool("block_pool");
  const int64_t reserve_mb = c.getInt("heap_reserve_mb", {-1, 1 << 20});
  p.heap_reserve_bytes =
      reserve_mb >= 0 ? std::size_t(reserve_mb) << 20 : heapReserveFor(p.filter.bounds, p.resolution);
  return p;
}

MappingNode::MappingNode(dds::Service& service, const core::Config& config)
    : service_(service),
      params_(MappingNodeParams::fromConfig(config)),
      filter_(params_.filter),
      gate_(params_.stamps) {
  namespace fs = std::filesystem;
  if (params_.block_pool) core::enableBlockPool();
  spdlog::info("{}; {}", core::hugePageHeapStatus(), core::blockPoolStatus());
  spdlog::info("range sensor {}: returns within its range are integrated", params_.sensor);
  if (!params_.state_dir.empty()) {
    fs::create_directories(params_.state_dir);
    const auto map_file = fs::path(params_.state_dir) / "map.swapmap";
    if (fs::exists(map_file)) {
      try {
        tree_ = load(map_file.string());
        if (std::abs(tree_->getResolution() - params_.resolution) > 1e-9) {
          spdlog::warn("persisted map has resolution {} (config {}): starting empty", tree_->getResolution(),
                       params_.resolution);
          tree_.reset();
        } else {
          spdlog::info("restored map from {} ({} nodes)", map_file.string(), tree_->size());
        }
      } catch (const std::exception& e) {
        spdlog::error("cannot restore {}: {}; starting with an empty map", map_file.string(), e.what());
      }
    }
    epoch_ = readEpoch(fs::path(params_.state_dir) / "epoch") + 1;
    try {
      writeEpoch(fs::path(params_.state_dir) / "epoch", epoch_);
    } catch (const core::FileError& e) {
      // Serving goes on; a later restart may reuse this epoch (replicas then resync by snapshot).
      spdlog::error("{}", e.what());
      service.setDegraded(true);
    }
  } else {
    // Without a state directory, the wall time in seconds keeps epochs increasing across restarts.
    epoch_ = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::seconds>(
                                       std::chrono::system_clock::now().time_since_epoch())
                                       .count()) &
             0xFFFFFF;
  }
  if (!tree_) tree_ = std::make_unique<octomap::OcTree>(params_.resolution);
  integrator_ = std::make_unique<Integrator>(*tree_, params_.filter.bounds, params_.integrator);
  auto& dp = service.participant();
  updates_ = std::make_unique<dds::Writer<msgs::mapping::MapUpdatePubSubType>>(dp, dds::topics::kMapUpdate);
  snapshots_ = std::make_unique<dds::Writer<msgs::mapping::MapSnapshotPubSubType>>(dp, dds::topics::kMapSnapshot);
  semantic_out_ = std::make_unique<dds::Writer<msgs::sensor::SegmentedCloudPubSubType>>(dp, dds::topics::kSemanticPoints);
  publishSnapshot();
  clouds_ = std::make_unique<dds::Reader<msgs::sensor::SegmentedCloudPubSubType>>(dp, dds::topics::kCloud);
  integration_ = std::thread([this] { integrateClouds(); });
}

MappingNode::~MappingNode() {
  stopping_ = true;
  integration_.join();
  clouds_.reset();
  spdlog::info("published {} semantic points in {} samples, of {} points in {} accepted clouds", semantic_points_,
               semantic_samples_, cloud_points_, scans_);
  persist();
  if (!params_.export_bt.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      exportBt(*tree_, params_.export_bt);
      spdlog::info("map exported to {}", params_.export_bt);
    } catch (const std::exception& e) {
      spdlog::error("cannot export {}: {}", params_.export_bt, e.what());
    }
  }
}

msgs::mapping::MapStats MappingNode::statsMsg() const {
  const auto& s = integrator_->statistics();
  msgs::mapping::MapStats m;
  m.free_m3(s.freeVolumeM3());
  m.occupied_m3(s.occupiedVolumeM3());
  m.unknown_m3(s.unknownVolumeM3());
  m.integrated_scans(scans_);
  m.rejected_points(rejected_points_);
  return m;
}

void MappingNode::integrateClouds() {
  if (params_.heap_reserve_bytes > 0) {
    // Here, so that without the block pool the arenas reserved are this thread's and its
    // workers' (see core/heap.hpp).
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t reserved = core::reserveTreeHeap(params_.heap_reserve_bytes, params_.integrator.num_threads);
    spdlog::info("heap: {} MiB reserved for the map to grow into (heap_reserve_mb), in {:.2f} s", reserved >> 20,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  // Scans wait in the reader's history, not in a DDS listener: integrating one takes tens of
  // milliseconds, and a listener thread that long busy would hold up every other sample and
  // acknowledgement of this process. The history is reliable and keep-all, 64 deep: when it is
  // full the sensor's writer waits, so no scan is dropped.
  while (!stopping_) {
    if (!clouds_->waitForSample(std::chrono::milliseconds(100))) continue;
    for (const auto& cloud : clouds_->take(1)) {
      // The largest cloud accepted takes seconds; a minute means the integration hangs, and the
      // service stops beating (Service::pledge).
      const auto pledge = service_.pledge("integration of scan " + std::to_string(cloud.header().seq()),
                                          std::chrono::minutes(1));
      try {
        onCloud(cloud);
      } catch (const std::exception& e) {
        spdlog::error("{}: cloud not integrated: {}", dds::topics::kCloud.name, e.what());
      }
    }
  }
}

void MappingNode::onCloud(const msgs::sensor::SegmentedCloud& cloud) {
  // Message-level checks: a malformed cloud is dropped whole and the map stays as it was.
  const size_t n = cloud.xyz().size() / 3;
  if (cloud.header().frame_id() != "world") {
    rejected_cloud_.record("frame '" + cloud.header().frame_id() + "' is not 'world'");
    return;
  }
  if (cloud.xyz().size() % 3 != 0 || cloud.flags().size() != n || cloud.semantic().size() != n) {
    rejected_cloud_.record("xyz/flags/semantic sizes do not match");
    return;
  }
  const auto now = service_.clock().valid() ? service_.clock().now() : cloud.header().stamp_ns();
  const auto stamp_verdict = gate_.check(static_cast<int64_t>(cloud.header().stamp_ns()), static_cast<int64_t>(now));
  if (stamp_verdict != StampVerdict::kAccepted) {
    rejected_cloud_.record(std::string("stamp ") + toString(stamp_verdict));
    return;
  }
  RawCloud raw;
  const auto& o = cloud.sensor_pose().position();
  raw.origin = octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z()));
  raw.points.resize(n);
  raw.flags.resize(n);
  raw.semantic_ids.resize(n);
  for (size_t i = 0; i < n; ++i) {
    raw.points[i] = octomap::point3d(cloud.xyz()[3 * i], cloud.xyz()[3 * i + 1], cloud.xyz()[3 * i + 2]);
    raw.flags[i] = (cloud.flags()[i] & msgs::sensor::POINT_NO_RETURN) ? kPointNoReturn : kPointHit;
    raw.semantic_ids[i] = cloud.semantic()[i];
  }
  ValidatedCloud valid;
  const auto report = filter_.filter(raw, valid);
  std::lock_guard<std::mutex> lock(mutex_);
  rejected_points_ += report.dropped() + (report.accepted() ? 0 : report.input_points);
  if (report.dropped() > 0) dropped_points_.record("non-finite, zero-length or invalid points", report.dropped());
  if (!report.accepted()) {
    rejected_cloud_.record(toString(report.verdict));
    return;
  }
  cloud_points_ += n;
  publishSemanticPoints(cloud, valid);  // before discretizing: meshing wants every point
  if (params_.discretize_endpoints) discretizeEndpoints(valid, *tree_);
  const auto result = integrator_->integrate(valid);
  ++scans_;
  ++revision_;
  msgs::mapping::MapUpdate update;
  update.header().stamp_ns(cloud.header().stamp_ns());
  update.header().frame_id("world");
  update.header().seq(revision_);
  update.seq((epoch_ << map::kEpochShift) | revision_);
  update.resolution(params_.resolution);
  update.keys().reserve(result.changed.size());
  update.log_odds().reserve(result.changed.size());
  for (const auto& c : result.changed) {
    update.keys().push_back(map::packKey(c.key));
    update.log_odds().push_back(c.log_odds);
  }
  update.stats(statsMsg());
  updates_->write(update);
  service_.recordSensorLag(cloud.header().stamp_ns());
}

void MappingNode::publishSemanticPoints(const msgs::sensor::SegmentedCloud& scan, const ValidatedCloud& valid) {
  msgs::sensor::SegmentedCloud out;
  for (size_t i = 0; i < valid.hits.size(); ++i) {
    const int32_t id = valid.hit_semantic_ids[i];
    if (id <= 0) continue;
    out.xyz().insert(out.xyz().end(), {valid.hits[i].x(), valid.hits[i].y(), valid.hits[i].z()});
    out.semantic().push_back(static_cast<uint16_t>(id));
  }
  if (out.semantic().empty()) return;
  out.flags().assign(out.semantic().size(), 0);
  out.header().stamp_ns(scan.header().stamp_ns());
  out.header().frame_id("world");
  out.header().seq(++semantic_samples_);
  out.sensor_pose(scan.sensor_pose());
  out.max_range(scan.max_range());
  semantic_points_ += out.semantic().size();
  semantic_out_->write(out);
}

void MappingNode::publishSnapshot() {
  msgs::mapping::MapSnapshot s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.header().stamp_ns(service_.clock().valid() ? service_.clock().now() : 0);
    s.header().frame_id("world");
    s.header().seq(revision_);
    s.seq((epoch_ << map::kEpochShift) | revision_);
    s.resolution(params_.resolution);
    const auto& b = params_.filter.bounds;
    s.bounds_min().x(b.min.x());
    s.bounds_min().y(b.min.y());
    s.bounds_min().z(b.min.z());
    s.bounds_max().x(b.max.x());
    s.bounds_max().y(b.max.y());
    s.bounds_max().z(b.max.z());
    s.octree(map::serializeTree(*tree_));
    s.stats(statsMsg());
  }
  snapshots_->write(s);
  last_snapshot_ = std::chrono::steady_clock::now();
}

void MappingNode::persist() {
  if (params_.state_dir.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (revision_ == persisted_revision_ && persisted_revision_ != 0) return;
  try {
    saveAtomically(*tree_, (std::filesystem::path(params_.state_dir) / "map.swapmap").string());
    persisted_revision_ = revision_;
    if (persist_failing_) spdlog::info("map persisted again (revision {})", revision_);
    persist_failing_ = false;
  } catch (const std::exception& e) {
    // The previous map file stays; mapping goes on, reported degraded until a save succeeds.
    if (!persist_failing_) spdlog::error("cannot persist the map: {}", e.what());
    persist_failing_ = true;
  }
  service_.setDegraded(persist_failing_);
  last_persist_ = std::chrono::steady_clock::now();
}

void MappingNode::step() {
  const auto now = std::chrono::steady_clock::now();
  // A replica that matched late (a planner or meshing started or restarted, or a discovery that
  // took a while) missed the updates so far and holds the newer ones until a snapshot: it gets one
  // now, not a period later (seconds in which an unpaced simulation flies on and plans fail).
  const int update_readers = updates_->readersEverMatched();
  if (update_readers != update_readers_seen_ ||
      now - last_snapshot_ >= std::chrono::duration<double>(params_.snapshot_period_s)) {
    update_readers_seen_ = update_readers;
    publishSnapshot();
  }
  if (now - last_persist_ >= std::chrono::duration<double>(params_.persist_period_s)) persist();
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& s = integrator_->statistics();
  char status[160];
  std::snprintf(status, sizeof(status),
                "%llu scans, %.0f m3 free, %.0f m3 occupied, %llu points rejected, %llu semantic points sent",
                static_cast<unsigned long long>(scans_), s.freeVolumeM3(), s.occupiedVolumeM3(),
                static_cast<unsigned long long>(rejected_points_), static_cast<unsigned long long>(semantic_points_));
  service_.setStatus(status);
}

}  // namespace swap::mapping
