#include "sim/world_check.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace swap::sim {

WorldReport checkWorld(const Simulator& sim, const ReachabilityParams& params) {
  const CoverageTracker& cov = sim.coverage();
  if (!(params.standoff_m > 0.0 && params.standoff_m < cov.lMax()))
    throw std::invalid_argument("ReachabilityParams: 'standoff_m' must be in (0, l_max = " + std::to_string(cov.lMax()) + ")");
  if (!(params.clearance_m >= 0.0)) throw std::invalid_argument("ReachabilityParams: 'clearance_m' must be >= 0");
  const Eigen::Vector3d box = sim.collisionChecker().boxSize() + Eigen::Vector3d::Constant(2.0 * params.clearance_m);
  const CollisionChecker inflated(sim.caster(), box);
  const World& world = sim.world();
  const double deg = M_PI / 180.0;
  const VehicleParams& gimbal = sim.vehicle().params();  // the camera looks at the element within its range

  std::map<int32_t, double> reach;
  const auto& elements = cov.elements();
  for (size_t i = 0; i < elements.size(); ++i) {
    const SurfaceElement& e = elements[i];
    const Eigen::Vector3d horizontal(e.normal.x(), e.normal.y(), 0.0);
    const double n_el = std::atan2(e.normal.z(), horizontal.norm());
    const double n_az = horizontal.norm() > 1e-9 ? std::atan2(e.normal.y(), e.normal.x()) : 0.0;
    bool seen = false;
    for (double del : params.offsets_deg) {
      for (double daz : params.offsets_deg) {
        const double el = n_el + del * deg, az = n_az + daz * deg;
        const Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        const Eigen::Vector3d eye = e.centre + params.standoff_m * dir;
        if (!world.bounds.contains(eye)) continue;
        const Pose4 pose = Pose4::fromPositionYaw(eye, std::atan2(-dir.y(), -dir.x()));
        if (inflated.collides(pose)) continue;
        const double pitch = std::clamp(-el, gimbal.gimbal_min_pitch_deg * deg, gimbal.gimbal_max_pitch_deg * deg);
        if (cov.isVisible(i, sim.camera().cameraPose(pose.toIsometry(), pitch))) {
          seen = true;
          break;
        }
      }
      if (seen) break;
    }
    if (seen) reach[e.semantic_id] += e.area_m2;
  }

  WorldReport r;
  r.name = world.name;
  r.triangles = world.soup.size();
  r.objects = world.objects.size();
  r.surface_elements = elements.size();
  r.semantic_area_m2 = cov.totalArea();
  r.l_max_m = cov.lMax();
  r.start_in_collision = sim.startInCollision();
  const auto per = cov.perSemantic();
  double reached = 0.0;
  for (const auto& info : world.semantics()) {
    SemanticReach s;
    s.info = info;
    const auto it = per.find(info.id);
    const double total = it == per.end() ? 0.0 : it->second.total_area_m2;
    s.reachable_fraction = total > 0.0 ? reach[info.id] / total : 0.0;
    reached += reach[info.id];
    r.semantics.push_back(s);
  }
  r.reachable_fraction = r.semantic_area_m2 > 0.0 ? reached / r.semantic_area_m2 : 0.0;
  return r;
}

std::string worldReportJson(const WorldReport& r) {
  nlohmann::ordered_json semantics = nlohmann::ordered_json::array();
  for (const auto& s : r.semantics)
    semantics.push_back({{"id", s.info.id},
                         {"class", s.info.semantic_class},
                         {"object", s.info.object_name},
                         {"area_m2", s.info.area_m2},
                         {"reachable_percent", 100.0 * s.reachable_fraction}});
  const nlohmann::ordered_json doc = {{"world", r.name},
                                      {"triangles", r.triangles},
                                      {"objects", r.objects},
                                      {"surface_elements", r.surface_elements},
                                      {"semantic_area_m2", r.semantic_area_m2},
                                      {"reachable_percent", 100.0 * r.reachable_fraction},
                                      {"l_max_m", r.l_max_m},
                                      {"start_in_collision", r.start_in_collision},
                                      {"semantics", semantics}};
  return doc.dump() + "\n";
}

}  // namespace swap::sim
