#pragma once
// Volumetric exploration (paper III-B, after GBPlanner): a dense random graph around the robot
// for local steps of high volumetric gain, and a sparse global graph kept across iterations with
// frontier vertices, used to reposition when local gain runs out and to return home in time.
// GainKind::kSurface turns the same planner into the GBPlannerMod baseline.

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "planner/collision.hpp"
#include "planner/gain.hpp"
#include "planner/graph.hpp"
#include "planner/occupancy_grid.hpp"
#include "planner/plan_types.hpp"

namespace swap::planner {

struct ExplorationParams {
  core::Vec3 local_half_extent{8.0, 8.0, 3.0};  ///< [m] local sampling box around the robot
  int max_vertices = 180;                        ///< local graph size
  int max_samples = 3000;                        ///< sampling attempts per iteration
  double edge_min = 0.6;                         ///< [m] closer samples are dropped
  double edge_max = 2.5;                         ///< [m] longest edge
  int max_neighbours = 8;                        ///< extra edges per new vertex (RRG)
  double lambda_length = 0.15;                   ///< [1/m] gain discount along the path
  double lambda_direction = 0.4;                 ///< [1/rad] penalty on turning away from the heading
  double min_local_gain_m3 = 1.0;                ///< [m^3] below this the global stage takes over
  double frontier_gain_m3 = 2.0;                 ///< [m^3] a vertex with this much gain is a frontier
  double min_local_gain_m2 = 1.0;                ///< [m^2] the same two for surface gain (GBPlannerMod):
  double frontier_gain_m2 = 2.0;                 ///< unseen surface cells count by their face area
  double frontier_spacing = 2.0;                 ///< [m] frontiers closer than this to another are merged
  double lambda_global = 0.05;                   ///< [1/m] frontier choice: gain * exp(-lambda * distance)
  double max_local_path = 6.0;                   ///< [m] local paths are cut here (replanning is frequent)
  double speed = 1.5;                            ///< [m/s] for path costs
  double homing_speed = 1.5;                     ///< [m/s] for the time-to-home estimate
  double home_reserve_s = 30.0;                  ///< [s] margin kept when deciding to return home
  uint64_t seed = 1;

  /// Throws core::ParamError naming the config key (in the planner's `exploration` section).
  void validate() const;
};

struct ExplorationRequest {
  core::Vec3 position = core::Vec3::Zero();
  double yaw = 0.0;
  double time_left_s = 1e9;  ///< [s] mission time left; triggers return home
  std::optional<core::Vec3> home;  ///< the mission's home (else the first position planned from)
};

struct ExplorationResult {
  PlanOutcome outcome = PlanOutcome::kNoPath;
  std::string reason;
  PlannedPath path;
  double gain = 0.0;        ///< [cells] gain of the chosen target
  double cost_s = 0.0;      ///< [s] path length / speed
  bool global = false;      ///< repositioning to a frontier
  bool homing = false;      ///< returning home
  double compute_s = 0.0;
  int local_vertices = 0;
  int frontiers = 0;
};

/// The local random graph (RRG) the exploration plans over: vertex 0 is `root`, samples in the
/// local box around it clipped to `bounds`, edges collision-checked by `checker` (prepared).
Graph sampleLocalGraph(const CollisionChecker& checker, const core::Vec3& root, const core::Aabb& bounds,
                       const ExplorationParams& params, std::mt19937_64& rng);

class ExplorationPlanner {
 public:
  ExplorationPlanner(const ExplorationParams& params, const CollisionParams& collision, const GainParams& gain,
                     GainKind kind);
  ~ExplorationPlanner();

  /// One planning iteration over `grid`. `validator` (optional) checks the chosen path exactly.
  ExplorationResult plan(const OccupancyGrid& grid, const ExplorationRequest& request,
                         const FclValidator* validator = nullptr);
  /// A path home along the global graph (or straight if free).
  ExplorationResult planHome(const OccupancyGrid& grid, const ExplorationRequest& request);

  /// Adds a path another behaviour planned (and checked) to the global graph, so that return
  /// home and repositioning know the space the robot flew through.
  void addTraversedPath(const OccupancyGrid& grid, const std::vector<core::Vec3>& points);

  const Graph& globalGraph() const { return global_; }
  int frontierCount() const { return static_cast<int>(frontiers_.size()); }
  /// [s] time to fly home from `p` at homing speed along the global graph (straight-line if unknown).
  double timeToHome(const core::Vec3& p) const;
  /// The largest of timeToHome over `points` (e.g. samples of a path about to be flown).
  double timeToHome(const std::vector<core::Vec3>& points) const;

 private:
  struct Frontier {
    int vertex;
    double gain;
  };
  void ensureEvaluator(const OccupancyGrid& grid);
  /// Gain in cells as m^3 of unknown space (volumetric) or m^2 of unseen surface (surface gain).
  double gainMeasure(double cells, const OccupancyGrid& grid) const;
  double minLocalGain() const;
  /// A sensor that does not see all around (a depth camera) first turns where it stands when that
  /// sees more than the local graph offers: the best yaw's gain, if at least the minimum.
  bool tryTurnInPlace(const OccupancyGrid& grid, const ExplorationRequest& request, ExplorationResult& result);
  double frontierGain() const;
  int connectToGlobal(const core::Vec3& p, const CollisionChecker& checker);
  PlannedPath pathAlong(const Graph& g, const std::vector<int>& vertices) const;
  PlannedPath shortcut(const PlannedPath& path, const CollisionChecker& checker) const;
  ExplorationResult globalStage(const OccupancyGrid& grid, const ExplorationRequest& request,
                                CollisionChecker& checker, int root);
  // The local stage of plan(), over the local graph and its shortest paths `sp` from the robot.
  struct LocalScores;
  std::vector<double> localGains(const Graph& local, const ShortestPaths& sp, double yaw);
  LocalScores scoreLocalPaths(const Graph& local, const ShortestPaths& sp, const std::vector<double>& gains,
                              const core::Vec3& root_p, double yaw) const;
  void rememberFrontiers(const OccupancyGrid& grid, const Graph& local, const ShortestPaths& sp,
                         const std::vector<double>& gains, const std::vector<int>& order, int global_root);
  /// Fills `result` with a path to the best local target that passes `validator`; false when none does.
  bool tryLocalTargets(const OccupancyGrid& grid, const ExplorationRequest& request, const FclValidator* validator,
                       const Graph& local, const ShortestPaths& sp, const LocalScores& scores, int global_root,
                       ExplorationResult& result);

  ExplorationParams params_;
  CollisionParams collision_params_;
  GainParams gain_params_;
  GainKind kind_;
  std::mt19937_64 rng_;
  std::unique_ptr<GainEvaluator> evaluator_;
  const OccupancyGrid* evaluator_grid_ = nullptr;
  Graph global_;
  int home_ = -1;
  std::vector<Frontier> frontiers_;
};

}  // namespace swap::planner
