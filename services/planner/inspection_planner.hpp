#pragma once
// Semantics inspection (paper III-D, Algorithm 2): a collision-free graph G_I around the semantic,
// the set L_i of not-yet-inspected faces each viewpoint would inspect, k randomised greedy set
// covers (pick among the top eta % by |L_i|, redundant picks dropped), each ordered by an open TSP
// tour from the robot over execution times (shortest G_I path vs yaw turn), and the cheapest tour.
// Where the camera has a gimbal, each viewpoint also aims the camera's pitch (paper: a level
// camera, for which flat tops are out of reach). Faces no collision-free viewpoint can inspect are
// residual surface, reported rather than planned for forever. A residual sweep (effort >= 1) searches
// harder for the faces left: more samples per face, the whole theta_max cone, closer distances,
// every face worth a tour, and for each face still without a view the systematic search of
// swap_sim --describe and more (views off the roadmap joined to it): its residual faces are the
// verdict "unreachable".

#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "planner/camera_model.hpp"
#include "planner/collision.hpp"
#include "planner/graph.hpp"
#include "planner/plan_types.hpp"
#include "planner/semantic_model.hpp"

namespace swap::planner {

struct InspectionParams {
  InspectionCamera camera;
  int candidate_tours = 10;          ///< k (paper: 10 in simulation)
  double top_share = 0.1;            ///< eta: pick at random among the top 10 % of vertices by |L_i|
  int graph_vertices = 250;          ///< uniform roadmap vertices evaluated as viewpoints (at least this many)
  double roadmap_density = 0.25;     ///< [1/m^3] uniform vertices per m^3 of the region: a large
                                     ///< semantic's roadmap stays connected (capped by max_roadmap_vertices)
  int max_roadmap_vertices = 2000;
  int viewpoint_samples = 8000;      ///< face-directed viewpoint samples at most (visibility)
  int tries_per_face = 3;            ///< samples aimed at one uncovered face before moving on
  int candidate_rounds = 2;          ///< sampling rounds: round r aims at faces fewer than r candidates see
  int yaw_samples = 8;               ///< yaws tried per uniform vertex
  double edge_max = 2.0;             ///< [m]
  double box_margin = 1.5;           ///< [m] added to the oriented box (beyond l_max)
  double min_view_distance = 0.7;    ///< [m] face-directed samples start here (clear of the surface voxels)
  double occlusion_end_margin = 0.3; ///< [m] cells this close to the face are the face itself
  double speed = 1.0;                ///< [m/s] for execution time
  double acceleration = 1.0;         ///< [m/s^2] for execution time: short hops never reach speed
  double yaw_rate = 1.0;             ///< [rad/s] for execution time
  double tsp_time_ms = 30;           ///< per candidate tour
  double min_tour_share = 0.03;      ///< a tour must inspect at least this share of the mesh area
  double cover_share = 0.97;         ///< a cover stops at this share of the inspectable area: the
                                     ///< last few percent cost a third of the viewpoints (next pass)
  uint64_t seed = 1;

  void validate() const;
};

struct InspectionResult {
  PlanOutcome outcome = PlanOutcome::kNoGain;
  std::string reason;
  PlannedPath path;
  std::vector<int> viewpoint_indices;  ///< indices into path.points that are viewpoints
  double cost_s = 0.0;
  size_t faces_to_inspect = 0;        ///< not yet inspected at planning time
  size_t faces_covered = 0;           ///< covered by the chosen tour
  size_t residual_faces = 0;          ///< no collision-free viewpoint inspects them
  std::vector<uint32_t> residual;     ///< those faces
  int graph_vertices = 0;
  int candidate_tours = 0;            ///< covers and tours evaluated (fewer than k past the deadline)
  std::vector<double> candidate_costs;  ///< each candidate tour's execution time [s], in order
  int chosen_tour = -1;                 ///< index into candidate_costs of the tour returned
  double compute_s = 0.0;
};

class InspectionPlanner {
 public:
  InspectionPlanner(const InspectionParams& params, const CollisionParams& collision);
  /// Past `deadline` no further viewpoint samples or candidate tours are started (the first tour
  /// always is). `effort` 0 is a normal plan, n >= 1 the n-th residual sweep (capped at 3).
  InspectionResult plan(const OccupancyGrid& grid, const SemanticModel& semantic, const core::Vec3& robot,
                        double robot_yaw,
                        std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
                        int effort = 0);
  const InspectionParams& params() const { return params_; }

 private:
  struct Plan;  // one plan's working state and its stages (region, roadmap, viewpoints, tours)

  InspectionParams params_;
  CollisionParams collision_;
  std::mt19937_64 rng_;
};

}  // namespace swap::planner
