#include "dds/bounds.hpp"

#include "swap_msgs/eval.h"
#include "swap_msgs/health.h"
#include "swap_msgs/map.h"
#include "swap_msgs/mission.h"
#include "swap_msgs/planner.h"
#include "swap_msgs/semantic.h"
#include "swap_msgs/sensor.h"
#include "swap_msgs/sim.h"
#include "swap_msgs/vehicle.h"

namespace swap::dds {

namespace {

// Collects the first violation: check("xyz", m.xyz().size(), limit) && ...
class Check {
 public:
  Check& size(const char* field, std::size_t n, std::size_t max) {
    if (why_.empty() && n > max) why_ = std::string(field) + ": " + std::to_string(n) + " > " + std::to_string(max);
    return *this;
  }
  Check& text(const char* field, const std::string& s) { return size(field, s.size(), bounds::kText); }
  template <class H>
  Check& header(const H& h) {
    return text("header.frame_id", h.frame_id());
  }
  std::string why() const { return why_; }

 private:
  std::string why_;
};

}  // namespace

std::string outOfBounds(const msgs::sensor::SegmentedCloud& m) {
  return Check()
      .header(m.header())
      .size("xyz", m.xyz().size(), 3 * bounds::kCloudPoints)
      .size("semantic", m.semantic().size(), bounds::kCloudPoints)
      .size("flags", m.flags().size(), bounds::kCloudPoints)
      .why();
}
std::string outOfBounds(const msgs::sensor::CameraView& m) { return Check().header(m.header()).why(); }
std::string outOfBounds(const msgs::mapping::MapUpdate& m) {
  return Check()
      .header(m.header())
      .size("keys", m.keys().size(), bounds::kMapKeys)
      .size("log_odds", m.log_odds().size(), bounds::kMapKeys)
      .why();
}
std::string outOfBounds(const msgs::mapping::MapSnapshot& m) {
  return Check().header(m.header()).size("octree", m.octree().size(), bounds::kOctreeBytes).why();
}
std::string outOfBounds(const msgs::semantic::SemanticMesh& m) {
  Check c;
  c.header(m.header())
      .text("semantic_class", m.semantic_class())
      .size("vertices", m.vertices().size(), bounds::kMeshVertices)
      .size("faces", m.faces().size(), bounds::kMeshFaces)
      .size("face_inspected", m.face_inspected().size(), bounds::kMeshFaces)
      .size("face_best_distance", m.face_best_distance().size(), bounds::kMeshFaces)
      .size("boundary_edges", m.boundary_edges().size(), bounds::kMeshFaces)
      .size("holes", m.holes().size(), bounds::kHoles);
  std::size_t hole_edges = 0;
  for (const auto& h : m.holes()) hole_edges += h.edges().size();
  return c.size("holes[].edges (all)", hole_edges, bounds::kMeshFaces).why();
}
std::string outOfBounds(const msgs::planner::PlanRequest& m) { return Check().header(m.header()).why(); }
std::string outOfBounds(const msgs::planner::PlanResult& m) {
  return Check().header(m.header()).text("reason", m.reason()).size("path", m.path().size(), bounds::kWaypoints).why();
}
std::string outOfBounds(const msgs::vehicle::PathCommand& m) {
  return Check().header(m.header()).size("waypoints", m.waypoints().size(), bounds::kWaypoints).why();
}
std::string outOfBounds(const msgs::vehicle::VehicleState& m) { return Check().header(m.header()).why(); }
std::string outOfBounds(const msgs::mission::MissionCommand& m) {
  return Check().header(m.header()).text("issuer", m.issuer()).why();
}
std::string outOfBounds(const msgs::mission::MissionStatus& m) {
  Check c;
  c.header(m.header())
      .text("detail", m.detail())
      .text("end_reason", m.end_reason())
      .text("last_command.issuer", m.last_command().issuer())
      .text("last_command.reason", m.last_command().reason())
      .size("semantics", m.semantics().size(), bounds::kSemantics)
      .size("timeline", m.timeline().size(), bounds::kTimeline)
      .size("flown_path", m.flown_path().size(), bounds::kTrajectory)
      .size("history", m.history().size(), bounds::kTrajectory)
      .size("compute_time_by_behaviour", m.compute_time_by_behaviour().size(), 16);
  for (const auto& t : m.timeline()) c.text("timeline[].reason", t.reason());
  for (const auto& s : m.semantics()) c.text("semantics[].note", s.note());
  return c.why();
}
std::string outOfBounds(const msgs::health::Heartbeat& m) {
  return Check().header(m.header()).text("service", m.service()).text("host", m.host()).text("status", m.status()).why();
}
std::string outOfBounds(const msgs::eval::EvalMetrics& m) {
  return Check().header(m.header()).size("semantics", m.semantics().size(), bounds::kSemantics).why();
}
std::string outOfBounds(const msgs::sim::Clock&) { return ""; }

}  // namespace swap::dds
