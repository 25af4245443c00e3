#pragma once
// The DDS node of swap_mapping: validates and integrates segmented clouds into the OctoMap (on a
// thread of its own, one scan at a time from the reader's history), publishes the changed voxels
// of every scan (`swap/map/update`) and a periodic full snapshot (`swap/map/snapshot`, transient
// local), forwards the semantic points of every validated scan to meshing
// (`swap/semantic/points`: what crosses the link to a ground station instead of the full cloud),
// and persists the map so a restart loses at most one persistence interval.
//
// Sequence numbers carry a restart epoch in their top bits (epoch << 40 | revision), so the
// revisions of a restarted service are newer than anything a replica holds and the replica
// resynchronises at its first snapshot.

#include <octomap/OcTree.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/config.hpp"
#include "core/log.hpp"
#include "dds/endpoints.hpp"
#include "dds/service.hpp"
#include "mapping/cloud_filter.hpp"
#include "mapping/integrator.hpp"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"

namespace swap::mapping {

struct MappingNodeParams {
  std::string sensor;  ///< the range sensor, described (its range is the filter's)
  double resolution = 0.2;
  FilterParams filter;
  StampGateParams stamps;
  IntegratorParams integrator;
  bool discretize_endpoints = true;  ///< one ray per end voxel (as octomap's discretize option)
  double snapshot_period_s = 5.0;    ///< [s wall] full snapshot interval
  double persist_period_s = 10.0;    ///< [s wall] map file interval
  std::string state_dir;             ///< map.swapmap + epoch file; "" = no persistence
  std::string export_bt;             ///< .bt written on stop; "" = none
  bool block_pool = true;            ///< the map's nodes from core/block_pool.hpp instead of malloc
  std::size_t heap_reserve_bytes = 0;  ///< heap touched at start for the map to grow into (core::reserveTreeHeap)

  static MappingNodeParams fromConfig(const core::Config& config);
};

class MappingNode : public dds::Node {
 public:
  MappingNode(dds::Service& service, const core::Config& config);
  ~MappingNode() override;
  void step() override;


 private:
  void integrateClouds();  // the integration thread: takes one scan at a time from clouds_
  void onCloud(const msgs::sensor::SegmentedCloud& cloud);
  void publishSemanticPoints(const msgs::sensor::SegmentedCloud& scan, const ValidatedCloud& valid);
  void publishSnapshot();
  void persist();
  msgs::mapping::MapStats statsMsg() const;

  dds::Service& service_;
  MappingNodeParams params_;
  CloudFilter filter_;
  StampGate gate_;
  std::mutex mutex_;  // guards the tree, the integrator and the counters
  std::unique_ptr<octomap::OcTree> tree_;
  std::unique_ptr<Integrator> integrator_;
  uint64_t epoch_ = 0;
  uint64_t revision_ = 0;
  uint64_t scans_ = 0;
  uint64_t rejected_points_ = 0;
  uint64_t persisted_revision_ = 0;
  bool persist_failing_ = false;  // the last save failed (logged once, heartbeat degraded)
  uint64_t semantic_samples_ = 0;  // published on swap/semantic/points (its header seq)
  uint64_t semantic_points_ = 0;
  uint64_t cloud_points_ = 0;      // of the accepted clouds, for the link's share of the sensor stream
  std::chrono::steady_clock::time_point last_snapshot_{}, last_persist_{};
  int update_readers_seen_ = 0;  // swap/map/update readers ever matched, at the last snapshot
  core::RateLimitedWarning rejected_cloud_{"cloud rejected"};
  core::RateLimitedWarning dropped_points_{"points dropped"};

  std::unique_ptr<dds::Writer<msgs::mapping::MapUpdatePubSubType>> updates_;
  std::unique_ptr<dds::Writer<msgs::mapping::MapSnapshotPubSubType>> snapshots_;
  std::unique_ptr<dds::Writer<msgs::sensor::SegmentedCloudPubSubType>> semantic_out_;
  std::unique_ptr<dds::Reader<msgs::sensor::SegmentedCloudPubSubType>> clouds_;
  std::atomic<bool> stopping_{false};
  std::thread integration_;
};

}  // namespace swap::mapping
