#pragma once
// The DDS node of swap_sim: the simulated robot on the same topics a real robot's drivers use.
// Publishes the clock, vehicle state, segmented lidar clouds, camera views and ground-truth
// metrics; flies the paths of `swap/vehicle/command`.
//
// Vehicle: `vehicle_interface: direct` flies the path commands itself and publishes the state and
// camera views; `vehicle_interface: px4` puts an emulated PX4 (px4_link.hpp) behind PX4's own DDS topics
// instead, for swap_vehicle_px4 to fly it: the vehicle starts landed below the world's start, and
// the bridge publishes the vehicle state and camera views from PX4's odometry. The simulator's
// camera still takes its ground-truth frames, and counts the times the vehicle left the world's
// bounds by more than `geofence_margin_m`.
//
// Time: the simulation advances in fixed steps, paced to `real_time_factor` times wall time
// (0 = as fast as the machine allows). It never outruns its consumers: clouds go out on a
// reliable keep-all topic, and when a consumer's queue is full the write blocks and the
// simulation waits (the clock is published as paused) instead of dropping the scan. It also
// waits for each scan to be mapped and for open plan requests, but not for a planner whose
// heartbeat is gone.
//
// Restart: with a state directory, the vehicle, sensor schedules and ground-truth metric are
// saved every `checkpoint_period_s` of simulated time; a swap_sim restarted after a crash or a
// SIGKILL resumes from there, the vehicle hovering (as an autopilot holds when its driver node
// dies) and its clock going on from the latest time it can have published. A requested stop
// (SIGTERM, the duration reached) removes the checkpoint: the next start is a new run.

#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/config.hpp"
#include "core/geometry.hpp"
#include "dds/endpoints.hpp"
#include "dds/service.hpp"
#include "sim/odometry.hpp"
#include "sim/open_requests.hpp"
#include "sim/px4_link.hpp"
#include "sim/simulator.hpp"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/simPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap::sim {

struct SimNodeParams {
  std::string world;               ///< world file
  double real_time_factor = 1.0;   ///< simulated seconds per wall second; 0 = unpaced
  double step_s = 0.02;            ///< [s] simulation step
  double state_rate_hz = 20.0;     ///< vehicle state publication rate (simulated time)
  double duration_s = 0.0;         ///< stop after this much simulated time; 0 = run until stopped
  std::string output_dir;          ///< metrics.csv + summary.json written here on stop; "" = none
  bool sync_map = true;            ///< wait until swap_mapping integrated the previous scan
  bool pause_while_planning = true;///< simulated time stands still while a plan request is open
  double sync_timeout_s = 2.0;     ///< [s wall] give up waiting for a consumer after this long
  double planning_timeout_s = 30.0;///< [s wall] an open plan request stops pausing after this long
  double planner_lost_s = 2.0;     ///< [s wall] no swap_planner heartbeat this long: its requests are not waited for
  std::string state_dir;           ///< checkpoint.json kept here, resumed from at start; "" = none
  double checkpoint_period_s = 0.5;///< [s sim] between checkpoints: a restart rolls back at most this
  std::string vehicle = "direct";  ///< direct | px4
  Px4LinkParams px4;               ///< for vehicle px4
  double geofence_margin_m = 1.0;  ///< [m] beyond the world's bounds counts as a geofence violation
  OdometryErrorParams odometry;    ///< the pose estimate's error (vehicle direct); all 0 = the truth
  SimulatorParams sim;

  static SimNodeParams fromConfig(const core::Config& config);
};

class SimNode : public dds::Node {
 public:
  SimNode(dds::Service& service, const core::Config& config);
  ~SimNode() override;
  void step() override;
  std::chrono::milliseconds period() const override { return std::chrono::milliseconds(5); }

 private:
  void stepOnce();
  /// Applies the queued path commands to the simulated vehicle (vehicle direct).
  void applyPathCommands();
  /// Steps the emulated PX4 and moves the simulated vehicle where it flew (vehicle px4).
  void startPx4();
  void stepPx4();
  void countGeofence();
  bool publishBlocking(const std::function<bool()>& write);
  void publishClock(bool paused);
  void publishState();
  void publishScan();
  void publishCamera();
  void publishCameraView();
  void publishMetrics();
  void writeOutputs();
  /// Resumes from state_dir/checkpoint.json if there is one; a bad one is set aside (.rejected).
  void resume();
  void saveCheckpoint();
  /// Waits (clock paused) until `ready()` or the wall timeout; false if it timed out.
  bool waitFor(const std::function<bool()>& ready, double timeout_s, const char* what);
  /// A planner is there to answer: its heartbeat is fresh.
  bool plannerAlive() const;
  static int64_t steadyNs();

  dds::Service& service_;
  SimNodeParams params_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<Px4Link> px4_;  // vehicle px4
  std::optional<OdometryError> odometry_;  // what the services see of the pose, when not the truth
  uint64_t estimates_ = 0;                 // white-noise sample index
  /// The transform from the truth to the estimate for a pose published now (identity: none).
  Eigen::Isometry3d estimateOf(const Pose4& truth);
  uint32_t geofence_violations_ = 0;
  bool outside_geofence_ = false;
  std::mutex command_mutex_;
  std::deque<msgs::vehicle::PathCommand> commands_;
  std::atomic<double> explored_volume_{0.0};  // written by the map reader's thread
  std::atomic<uint64_t> last_map_stamp_{0};
  std::mutex planning_mutex_;
  OpenRequests open_requests_;
  std::atomic<int64_t> planner_beat_ns_{0};  // steady-clock time of swap_planner's last heartbeat
  double last_scan_stamp_ = -1.0;
  double next_scan_ = 0.0, next_frame_ = 0.0, next_state_ = 0.0;
  uint64_t seq_ = 0;
  std::chrono::steady_clock::time_point wall_start_;
  double sim_start_ = 0.0;
  bool finished_ = false;
  double next_checkpoint_ = 0.0;
  bool checkpoint_failing_ = false;
  // Where the wall time of an unpaced run goes (logged, and in summary.json): the sim sets the
  // pace only for what it does itself; the rest it waits for.
  std::map<std::string, double> waited_s_;  // by what was waited for
  double scan_cast_s_ = 0.0;

  std::unique_ptr<dds::Writer<swap::msgs::sim::ClockPubSubType>> clock_;
  std::unique_ptr<dds::Writer<msgs::vehicle::VehicleStatePubSubType>> state_;
  std::unique_ptr<dds::Writer<msgs::sensor::SegmentedCloudPubSubType>> cloud_;
  std::unique_ptr<dds::Writer<msgs::sensor::CameraViewPubSubType>> camera_;
  std::unique_ptr<dds::Writer<msgs::eval::EvalMetricsPubSubType>> metrics_;
  std::unique_ptr<dds::Reader<msgs::vehicle::PathCommandPubSubType>> commands_reader_;
  std::unique_ptr<dds::Reader<msgs::mapping::MapUpdatePubSubType>> map_reader_;
  std::unique_ptr<dds::Reader<msgs::planner::PlanRequestPubSubType>> request_reader_;
  std::unique_ptr<dds::Reader<msgs::planner::PlanResultPubSubType>> result_reader_;
  std::unique_ptr<dds::Reader<msgs::health::HeartbeatPubSubType>> health_reader_;
};

}  // namespace swap::sim
