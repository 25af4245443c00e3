#pragma once
// Semantics hole coverage (paper III-C, Algorithm 1), one step: for every boundary edge of the
// semantic's holes, depth-sensor viewpoints are sampled in spherical coordinates around the edge
// midpoint up to d_v_max; a sample is kept when it is collision-free, sees the midpoint (within
// the sensor's vertical field of view, unoccluded) and connects to the hole coverage graph G_H;
// the one with the lowest viewing angle theta_v (to the tangent of the boundary face, pointing
// into the hole) below theta_H_max is the edge's viewpoint. Viewpoints are then reduced greedily
// (one serves every edge within d_v_max it sees under the angle) and the path leads to the
// closest along G_H. The caller flies it, lets the mesh update, and asks again.

#include <random>
#include <string>
#include <vector>

#include "planner/collision.hpp"
#include "planner/gain.hpp"
#include "planner/graph.hpp"
#include "planner/plan_types.hpp"
#include "planner/semantic_model.hpp"

namespace swap::planner {

struct HoleCoverageParams {
  double d_v_max = 4.0;                 ///< [m] farthest viewpoint from its edge
  double d_v_min = 0.8;                 ///< [m] nearest
  double theta_h_max = 75.0 * M_PI / 180;  ///< [rad] theta_H_max (paper: 75 deg)
  Frustum sensor;                          ///< the range sensor's field of view (range unused: d_v_max is)
  int samples_per_edge = 30;
  int max_edges = 150;                  ///< edges evaluated per step (spread over all holes)
  int graph_vertices = 150;             ///< G_H vertices around the robot and the semantic
  double edge_max = 2.5;                ///< [m]
  double speed = 1.0;                   ///< [m/s]
  uint64_t seed = 1;

  void validate() const;
};

struct HoleCoverageResult {
  PlanOutcome outcome = PlanOutcome::kNoGain;
  std::string reason;
  PlannedPath path;
  core::Vec3 viewpoint = core::Vec3::Zero();
  size_t boundary_edges = 0;       ///< hole edges considered
  size_t edges_with_viewpoint = 0; ///< edges that got an admissible viewpoint (|W_c|)
  size_t selected_viewpoints = 0;  ///< |W_s| after the greedy reduction
  size_t edges_served = 0;         ///< edges the chosen viewpoint serves
  double cost_s = 0.0;
  double compute_s = 0.0;
};

/// theta_v of a viewpoint for a boundary edge: angle between the in-plane tangent of the
/// boundary face pointing away from the face (into the hole) and the vector midpoint -> viewpoint.
double holeViewingAngle(const SemanticModel& semantic, const BoundaryEdge& edge, const core::Vec3& viewpoint);

class HoleCoveragePlanner {
 public:
  HoleCoveragePlanner(const HoleCoverageParams& params, const CollisionParams& collision);
  HoleCoverageResult plan(const OccupancyGrid& grid, const SemanticModel& semantic, const core::Vec3& robot,
                          double robot_yaw);

 private:
  HoleCoverageParams params_;
  CollisionParams collision_;
  std::mt19937_64 rng_;
};

}  // namespace swap::planner
