// World diagnostics: per-semantic area and how much of it a camera can reach at all, i.e. the
// upper bound of the coverage metric for a collision-free, level camera. Used to check that a
// world is flyable and inspectable before spending a mission on it.
#pragma once

#include "sim/simulator.hpp"

#include <string>
#include <vector>

namespace swap::sim {

/// How viewpoints are sampled around each surface element.
struct ReachabilityParams {
  double standoff_m = 0.6;             ///< camera distance from the element (must be < l_max)
  double clearance_m = 0.1;            ///< extra margin around the robot box for the viewpoint
  std::vector<double> offsets_deg = {0, 15, -15, 30, -30, 43, -43};  ///< around the normal, in elevation and azimuth
};

/// One semantic's numbers.
struct SemanticReach {
  SemanticInfo info;
  double reachable_fraction = 0.0;  ///< share of its area visible from some sampled free viewpoint
};

/// Whole-world numbers.
struct WorldReport {
  std::string name;
  size_t triangles = 0;
  size_t objects = 0;
  size_t surface_elements = 0;
  double semantic_area_m2 = 0.0;
  double reachable_fraction = 0.0;
  double l_max_m = 0.0;
  bool start_in_collision = false;
  std::vector<SemanticReach> semantics;
};

/// Samples viewpoints along directions near each element's normal and keeps the first that is in
/// bounds, collision-free (inflated robot box) and sees the element. Throws std::invalid_argument
/// if the standoff is not below l_max.
WorldReport checkWorld(const Simulator& sim, const ReachabilityParams& params = {});

/// The report as one JSON object.
std::string worldReportJson(const WorldReport& report);

}  // namespace swap::sim
