#pragma once
// The DDS node of swap_meshing: accumulates each semantic's points from `swap/semantic/points`
// (the semantic part of every scan, forwarded by swap_mapping),
// re-meshes changed semantics at a fixed rate on a worker (ingestion never waits for CGAL),
// marks the faces each camera view inspects (occlusion by the volumetric map replica and the
// meshes), publishes one SemanticMesh per semantic, and journals the clouds to disk.

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/config.hpp"
#include "core/log.hpp"
#include "dds/endpoints.hpp"
#include "dds/service.hpp"
#include "map/map_replica.hpp"
#include "meshing/cloud_journal.hpp"
#include "meshing/ply_io.hpp"
#include "meshing/semantic_mesher.hpp"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"

namespace swap::meshing {

struct MeshingNodeParams {
  MesherParams mesher;
  double r_min_px_per_cm2 = 20.67;    ///< inspection resolution; with each view's intrinsics it gives l_max
  double remesh_period_s = 1.0;       ///< [s wall] changed semantics are re-meshed this often
  double checkpoint_period_s = 30.0;  ///< [s wall] cloud checkpoint interval
  double marks_period_s = 5.0;        ///< [s wall] camera marks saved this often
  std::string state_dir;              ///< journal + checkpoint; "" = no persistence
  bool occlusion_by_map = true;       ///< views are also blocked by occupied map voxels
  std::string sensor;                 ///< the range sensor, described (for the log)

  static MeshingNodeParams fromConfig(const core::Config& config);
};

class MeshingNode : public dds::Node {
 public:
  MeshingNode(dds::Service& service, const core::Config& config);
  ~MeshingNode() override;
  void step() override;

 private:
  void onCloud(const msgs::sensor::SegmentedCloud& cloud);
  void onCamera(const msgs::sensor::CameraView& view);
  void work();
  void publish(uint32_t semantic_id);
  void checkpoint();
  /// Saves each semantic's mesh with its camera marks (marks/semantic_ID.ply in the state dir).
  void saveMarks();
  void restoreMarks();

  dds::Service& service_;
  MeshingNodeParams params_;
  SemanticMesher mesher_;
  map::MapReplica replica_;
  std::unique_ptr<CloudJournal> journal_;
  std::mutex journal_mutex_;  // a checkpoint must not interleave with appends; guards persist_error_
  std::string persist_error_;  // last failed journal write or checkpoint; "" = persisting fine
  std::map<uint32_t, uint64_t> revisions_;
  std::mutex publish_mutex_;
  std::atomic<bool> stopping_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  std::chrono::steady_clock::time_point last_checkpoint_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_marks_ = std::chrono::steady_clock::now();
  std::string marks_error_;  // last failed save of the marks; "" = fine (main loop only)
  core::RateLimitedWarning rejected_{"meshing input rejected"};
  core::RateLimitedWarning unjournaled_{"points meshed but not journaled"};

  std::unique_ptr<dds::Writer<msgs::semantic::SemanticMeshPubSubType>> meshes_;
  std::unique_ptr<dds::Reader<msgs::sensor::SegmentedCloudPubSubType>> clouds_;
  std::atomic<uint64_t> received_points_{0};   // on swap/semantic/points, before validation
  std::atomic<uint64_t> received_samples_{0};
  std::unique_ptr<dds::Reader<msgs::sensor::CameraViewPubSubType>> cameras_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapSnapshotPubSubType>> snapshots_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapUpdatePubSubType>> updates_;
  std::thread worker_;
};

}  // namespace swap::meshing
