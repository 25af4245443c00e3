#pragma once
// The DDS node of swap_supervisor: drives MissionStateMachine from the mission clock and DDS
// events, sends plan requests and paths, publishes MissionStatus, and applies the failsafes
// (hold on a lost heartbeat, return home along the flown trajectory when the planner is gone).
//
// Planning is charged to mission time: after a result arrives, the vehicle keeps hovering for the
// planner's reported compute time (or a fixed model, for reproducible runs) before the path is sent.

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include "core/config.hpp"
#include "core/log.hpp"
#include "dds/endpoints.hpp"
#include "dds/service.hpp"
#include "supervisor/flown_path.hpp"
#include "supervisor/mission_checkpoint.hpp"
#include "supervisor/mission_state_machine.hpp"
#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap::supervisor {

struct SupervisorNodeParams {
  Params mission;
  bool auto_start = false;           ///< start by itself once every service is alive
  bool exit_when_done = false;       ///< end the process when the mission is done/aborted
  double heartbeat_timeout_s = 2.0;  ///< [s wall] no heartbeat this long = lost
  std::string planner_service = "swap_planner";
  std::string mapping_service = "swap_mapping";
  std::string vehicle_service = "auto";  ///< heartbeat name; auto: the service publishing the vehicle state
  double takeoff_altitude_m = 1.5;       ///< a mission started on the ground takes off this high first
  double takeoff_timeout_s = 30.0;       ///< [s mission] for the takeoff, or the start fails
  bool fixed_compute_charge = false;     ///< charge a fixed model instead of measured compute time
  std::map<int, double> fixed_charge_s;  ///< per behaviour, for the fixed model
  double status_period_s = 0.5;          ///< [s wall]
  double history_period_s = 5.0;         ///< [s mission]
  std::string state_dir;                 ///< mission state saved here ("" = none)
  double checkpoint_period_s = 1.0;      ///< [s wall] and at every mode change

  static SupervisorNodeParams fromConfig(const core::Config& config);
};

class SupervisorNode : public dds::Node {
 public:
  SupervisorNode(dds::Service& service, const core::Config& config);
  ~SupervisorNode() override;
  void step() override;

 private:
  // DDS input, each on the middleware's listener thread.
  void onResult(const msgs::planner::PlanResult& r);
  void onVehicle(const msgs::vehicle::VehicleState& s);
  void onMesh(const msgs::semantic::SemanticMesh& m);
  void onSighting(const msgs::sensor::SegmentedCloud& c);
  void onCommand(const msgs::mission::MissionCommand& c, const dds::fdds::SampleInfo& info);
  void onBeat(const msgs::health::Heartbeat& hb, const dds::fdds::SampleInfo& info);

  /// A start (a ground command, or automatic): with the vehicle on the ground it takes off first
  /// and the mission starts once it hovers; the command's answer waits for that.
  void start(double now_s, const msgs::mission::CommandReply& reply);
  void startMachine(double now_s, msgs::mission::CommandReply reply);
  void takeoffProgress(const msgs::vehicle::VehicleState& s);
  void failTakeoff(const std::string& why);
  void autoStart(double now_s, std::string& missing);

  void apply(const StepResult& result);
  void sendPath(uint64_t path_id, const std::vector<msgs::vehicle::Waypoint>& waypoints);
  void hold();
  void publishStatus();
  double now() const;
  /// The watched service a heartbeat's name is (services.* in the config), if any.
  std::optional<Service> watchedService(const std::string& name) const;
  const std::string& serviceName(Service service) const;
  /// Takes up the mission saved in the state directory, if there is one worth resuming.
  void resumeSavedMission(double now_s);
  void saveMission();

  dds::Service& service_;
  SupervisorNodeParams params_;
  std::mutex mutex_;  // guards everything below (DDS callbacks and the main loop)
  MissionStateMachine machine_;
  std::map<uint64_t, msgs::planner::PlanResult> results_;  // found paths waiting to be flown
  struct Deferred {
    double due_s;
    msgs::planner::PlanResult result;
  };
  std::deque<Deferred> deferred_;  // results hovering out their compute time
  std::optional<msgs::vehicle::VehicleState> vehicle_;
  std::optional<msgs::common::Vec3> home_;  // position at mission start
  uint64_t arrived_path_ = 0;
  struct Takeoff {
    uint64_t path_id = 0;
    double started_s = 0;
    msgs::mission::CommandReply reply;  // the start's answer, given once the vehicle hovers
  };
  std::optional<Takeoff> takeoff_;
  uint64_t takeoffs_ = 0;
  double next_auto_start_s_ = 0;  // after a failed takeoff
  static constexpr uint64_t kTakeoffPathIds = 1ull << 62;  // above every plan's path id
  bool vehicle_suspended_ = false;
  // services.vehicle auto: who publishes the vehicle state, and the heartbeat name it beats under.
  std::string vehicle_writer_, vehicle_name_;
  FlownPath path_;  // the flown trajectory, for the status and the fallback way home
  static constexpr std::chrono::seconds kHomeEstimatePeriod{1};  // [wall] between time-to-home estimates
  std::chrono::steady_clock::time_point last_home_estimate_{};
  HomeEstimate home_estimate_;
  std::vector<msgs::mission::ProgressSample> history_;
  double coverage_ = 0.0, explored_ = 0.0, compute_total_ = 0.0;
  std::vector<double> compute_by_behaviour_ = std::vector<double>(4, 0.0);
  std::map<uint16_t, std::pair<double, double>> semantic_area_;  // inspected, total
  bool started_ = false, finished_ = false;
  Mode last_mode_ = Mode::kIdle;
  uint64_t seq_ = 0;
  std::chrono::steady_clock::time_point last_status_{};
  msgs::mission::CommandReply last_command_;  // answer to the last mission command, in the status
  std::deque<uint64_t> handled_commands_;     // ids acted on (tools send a command until answered)
  bool status_due_ = false;                   // publish the status (with that answer) at the next step
  core::RateLimitedWarning waiting_to_start_{"automatic start waiting", std::chrono::seconds(10)};
  core::RateLimitedWarning forged_beats_{"heartbeat rejected: its service is not its sender"};
  bool resume_checked_ = false;  // the state directory was looked at
  std::chrono::steady_clock::time_point last_save_{};
  bool save_failing_ = false;

  std::unique_ptr<dds::Writer<msgs::planner::PlanRequestPubSubType>> requests_;
  std::unique_ptr<dds::Writer<msgs::vehicle::PathCommandPubSubType>> paths_;
  std::unique_ptr<dds::Writer<msgs::mission::MissionStatusPubSubType>> status_;
  std::unique_ptr<dds::Reader<msgs::planner::PlanResultPubSubType>> results_reader_;
  std::unique_ptr<dds::Reader<msgs::vehicle::VehicleStatePubSubType>> vehicle_reader_;
  std::unique_ptr<dds::Reader<msgs::semantic::SemanticMeshPubSubType>> meshes_reader_;
  std::unique_ptr<dds::Reader<msgs::sensor::SegmentedCloudPubSubType>> sightings_reader_;
  std::unique_ptr<dds::Reader<msgs::mission::MissionCommandPubSubType>> commands_reader_;
  std::unique_ptr<dds::Reader<msgs::health::HeartbeatPubSubType>> health_reader_;
  std::unique_ptr<dds::Reader<msgs::eval::EvalMetricsPubSubType>> metrics_reader_;
};

}  // namespace swap::supervisor
