#pragma once
// The DDS node of swap_planner: keeps a map replica (and its dense grid) in sync, answers
// PlanRequests on a worker thread so planning never blocks map ingestion, publishes PlanResults.

#include <array>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/config.hpp"
#include "core/log.hpp"
#include "dds/endpoints.hpp"
#include "dds/service.hpp"
#include "map/map_replica.hpp"
#include "planner/exploration_planner.hpp"
#include "planner/hole_coverage_planner.hpp"
#include "planner/inspection_planner.hpp"
#include "sensor/range_sensor.hpp"
#include "swap_msgs/enum_names.hpp"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"

namespace swap::planner {

/// Which planner answers exploration requests (the paper's comparison).
enum class PlannerMode { kSwap, kGbplanner, kGbplannerMod };

struct PlannerNodeParams {
  PlannerMode mode = PlannerMode::kSwap;
  sensor::RangeSensor
      sensor;  ///< the robot's range sensor (sensor.yaml): the gain's and hole viewpoints' field of view
  ExplorationParams exploration;
  CollisionParams collision;
  GainParams gain;
  InspectionParams inspection;
  HoleCoverageParams hole_coverage;
  double r_min_px_per_cm2 = 20.67;  ///< with the camera views' intrinsics gives l_max
  bool validate_with_fcl = true;
  double max_time_budget_s = 60.0;  ///< a request's planning time is capped at this

  static PlannerNodeParams fromConfig(const core::Config& config);
};

class PlannerNode : public dds::Node {
 public:
  PlannerNode(dds::Service& service, const core::Config& config);
  ~PlannerNode() override;
  void step() override;

 private:
  /// Map and camera input waiting for the grid while a plan holds it: at most one snapshot (the
  /// newest; the replica would skip the others) and kMaxGridInputBytes in all, the oldest updates
  /// dropped beyond (the replica then buffers the later ones until the next snapshot).
  struct GridInput {
    std::function<void()> apply;
    std::size_t bytes = 0;
    bool snapshot = false;
  };
  /// Why the replica refused the sample ("" when it took it or it was stale).
  std::string onSnapshot(const msgs::mapping::MapSnapshot& snapshot);
  std::string onUpdate(const msgs::mapping::MapUpdate& update);
  void onCamera(const msgs::sensor::CameraView& view);
  void onRequest(const msgs::planner::PlanRequest& request, const dds::fdds::SampleInfo& info);
  void onMesh(const msgs::semantic::SemanticMesh& mesh);
  /// Runs `apply` on the grid thread (under grid_mutex_): a DDS listener never waits for a plan.
  void onGridInput(GridInput input);
  /// The grid thread: map and camera input, in arrival order.
  void applyGridInput();
  /// The planning thread: superseded requests answered, then one plan.
  void work();
  /// One request answered: checked, planned by the behaviour's planner, its path as waypoints.
  msgs::planner::PlanResult answer(const msgs::planner::PlanRequest& request);
  /// A result's header and the request's ids (worker thread).
  msgs::planner::PlanResult resultFor(const msgs::planner::PlanRequest& request) const;
  /// The result of a request not planned (worker thread): `status` with `reason`.
  msgs::planner::PlanResult unanswered(const msgs::planner::PlanRequest& request, msgs::planner::PlanStatus status,
                                       const std::string& reason);
  /// The exact collision check of the map's current tree, if configured (grid_mutex_ held).
  std::unique_ptr<FclValidator> exactValidator();
  /// The last mesh of a semantic, if one was received.
  std::optional<SemanticModel> meshOf(uint32_t semantic_id);
  /// Hole coverage or inspection of `model` (grid_mutex_ held); an inspection's residual faces
  /// go into `result`.
  ExplorationResult planSemantic(const msgs::planner::PlanRequest& request, const SemanticModel& model,
                                 const core::Vec3& start, double yaw, std::chrono::steady_clock::time_point started,
                                 msgs::planner::PlanResult& result);
  /// "plan compute [ms]: exploration 812 plans, median 45, p95 120, max 300; ...": for the logs
  /// at stop (the scaling study reads it).
  std::string computeTimeSummary() const;
  /// A found path that fails the exact check becomes no_path, with where it failed.
  void rejectIfColliding(ExplorationResult& planned, const FclValidator* validator, const core::Vec3& start) const;

  dds::Service& service_;
  PlannerNodeParams params_;
  map::MapReplica replica_;
  std::mutex grid_mutex_;  // guards grid_ and the planners
  std::unique_ptr<OccupancyGrid> grid_;
  std::unique_ptr<ExplorationPlanner> exploration_;
  std::unique_ptr<InspectionPlanner> inspection_;
  std::unique_ptr<HoleCoveragePlanner> hole_coverage_;
  std::mutex meshes_mutex_;
  std::map<uint32_t, SemanticModel> meshes_;
  bool have_camera_intrinsics_ = false;
  std::array<std::vector<double>, msgs::kCountBehaviour> compute_ms_;  ///< per behaviour, worker thread

  std::mutex queue_mutex_;  // guards the request queue, superseded_, grid_input_ and stopping_
  std::condition_variable queue_cv_;
  struct Queued {
    msgs::planner::PlanRequest request;
    eprosima::fastrtps::rtps::GUID_t writer;
  };
  std::deque<Queued> queue_;                                                ///< at most one request per writer
  std::deque<std::pair<msgs::planner::PlanRequest, uint32_t>> superseded_;  ///< (request, by request id)
  static constexpr std::size_t kMaxGridInputBytes = 128u << 20;
  std::deque<GridInput> grid_input_;  ///< see GridInput
  std::size_t grid_input_bytes_ = 0;
  core::RateLimitedWarning grid_input_dropped_{"map input dropped while a plan held the grid"};
  std::condition_variable grid_input_cv_;
  bool stopping_ = false;
  uint64_t answered_ = 0;

  std::unique_ptr<dds::Writer<msgs::planner::PlanResultPubSubType>> results_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapSnapshotPubSubType>> snapshots_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapUpdatePubSubType>> updates_;
  std::unique_ptr<dds::Reader<msgs::sensor::CameraViewPubSubType>> cameras_;
  std::unique_ptr<dds::Reader<msgs::planner::PlanRequestPubSubType>> requests_;
  std::unique_ptr<dds::Reader<msgs::semantic::SemanticMeshPubSubType>> meshes_reader_;
  std::thread worker_;
  std::thread grid_worker_;
};

}  // namespace swap::planner
