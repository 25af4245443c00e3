#pragma once
// What the ground station knows about the mission, from DDS samples (live) or a report directory
// (replay), and the JSON the web page reads: /api/state, /api/map, /api/meshes.
//
// Inputs come from DDS listener threads and HTTP threads at once: every method locks. Each part
// the page draws has a version that grows when it changes, so /api/events can tell the page what
// to fetch again, and the (large) map and mesh documents are built once per version.

#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "map/map_replica.hpp"
#include "swap_msgs/eval.h"
#include "swap_msgs/health.h"
#include "swap_msgs/map.h"
#include "swap_msgs/mission.h"
#include "swap_msgs/planner.h"
#include "swap_msgs/semantic.h"
#include "swap_msgs/vehicle.h"

namespace swap::ground {

/// JSON text that is valid UTF-8 whatever the strings held (invalid bytes become U+FFFD).
inline std::string toJson(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

using SteadyTime = std::chrono::steady_clock::time_point;

struct ViewLimits {
  size_t max_series_points = 400;   ///< per coverage series; older points are thinned beyond this
  size_t max_voxels = 200000;       ///< occupied voxels sent to the page (the rest is counted)
  double heartbeat_timeout_s = 2.0; ///< [s wall] a service silent this long is shown as lost
};

/// Versions of the parts of the view; a part changed when its number grew.
struct Versions {
  uint64_t state = 0, map = 0, meshes = 0;
  bool operator==(const Versions& o) const { return state == o.state && map == o.map && meshes == o.meshes; }
  bool operator!=(const Versions& o) const { return !(*this == o); }
};


/// Why a received mesh cannot be drawn ("" when it can): indices beyond the vertices, non-finite
/// vertices, per-face arrays of the wrong length.
std::string meshProblem(const msgs::semantic::SemanticMesh& mesh);

class MissionView {
 public:
  explicit MissionView(ViewLimits limits = {});

  /// "live" or "replay"; `detail` names the report directory in replay.
  void setSource(const std::string& source, const std::string& detail = "");

  void onStatus(const msgs::mission::MissionStatus& status);
  void onVehicle(const msgs::vehicle::VehicleState& state);
  void onMetrics(const msgs::eval::EvalMetrics& metrics);
  void onHeartbeat(const msgs::health::Heartbeat& beat, SteadyTime now);
  /// Rejects (returns the reason) a mesh that cannot be drawn; keeps the previous one then.
  std::string onMesh(const msgs::semantic::SemanticMesh& mesh);
  /// Only found paths replace the planned path (a failed plan leaves the last one shown).
  void onPlan(const msgs::planner::PlanResult& result);
  /// Through the map replica (snapshot + in-sequence updates); the reason when rejected.
  std::string onMapSnapshot(const msgs::mapping::MapSnapshot& snapshot);
  std::string onMapUpdate(const msgs::mapping::MapUpdate& update);

  Versions versions() const;
  /// Blocks until a version differs from `seen`, the timeout passes or close() is called; returns
  /// the versions then.
  Versions waitForChange(const Versions& seen, std::chrono::milliseconds timeout);
  /// Wakes every waitForChange (the server is stopping).
  void close();
  bool closed() const;

  /// The whole small state: mode, budgets, coverage (and its history per semantic), services,
  /// robot, flown and planned path.
  nlohmann::json state(SteadyTime now) const;
  /// Occupied voxel centres, flat [x0, y0, z0, x1, ...] in centimetres, with the voxel size.
  std::string mapJson();
  /// Every semantic's mesh: flat vertices (mm), faces, per-face inspected and best distance (cm, -1 none).
  std::string meshesJson();

 private:
  struct Series {
    std::vector<std::pair<double, double>> points;  // (mission time s, coverage 0..1)
  };
  void addPoint(Series& series, double t, double value);
  void bump(uint64_t Versions::*part);

  ViewLimits limits_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool closed_ = false;
  Versions versions_;
  std::string source_ = "live", source_detail_;
  std::optional<msgs::mission::MissionStatus> status_;
  std::optional<msgs::vehicle::VehicleState> vehicle_;
  std::optional<msgs::eval::EvalMetrics> metrics_;
  std::optional<msgs::planner::PlanResult> plan_;
  struct Beat {
    msgs::health::Heartbeat beat;
    SteadyTime at;
  };
  std::map<std::string, Beat> heartbeats_;
  std::map<uint16_t, msgs::semantic::SemanticMesh> meshes_;
  // Coverage over mission time: key 0 = all semantics; "truth" from the simulator's ground
  // truth (EvalMetrics), "mesh" from the supervisor's share of inspected mesh area.
  std::map<uint16_t, Series> truth_series_, mesh_series_;
  map::MapReplica map_;
  std::string map_json_, meshes_json_;  // built for map_json_version_ / meshes_json_version_
  uint64_t map_json_version_ = ~0ULL, meshes_json_version_ = ~0ULL;
};

}  // namespace swap::ground
