#include "dds/validation.hpp"

#include <cmath>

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

constexpr double kInf = INFINITY;
/// No quantity of swap's (metres, seconds, square or cubic metres, voxels) comes near this.
constexpr double kHuge = 1e12;
constexpr std::size_t kNone = std::size_t(-1);
/// A share that rounding may put a few ulps above 1.
constexpr double kShareMax = 1 + 1e-6;

bool finite(double v) { return std::isfinite(v) && std::abs(v) <= kHuge; }

/// The first index in [0, n) where bad(i) holds, kNone if none.
template <class Bad>
std::size_t firstWhere(std::size_t n, Bad&& bad) {
  for (std::size_t i = 0; i < n; ++i)
    if (bad(i)) return i;
  return kNone;
}

// Collects the first violation: Check().size("xyz", m.xyz().size(), limit).finite(...)...why()
class Check {
 public:
  Check& size(const char* field, std::size_t n, std::size_t max) {
    if (ok() && n > max) why_ = std::string(field) + ": " + std::to_string(n) + " > " + std::to_string(max);
    return *this;
  }
  Check& text(const char* field, const std::string& s) { return size(field, s.size(), bounds::kText); }
  /// A quantity: finite and within [lo, hi] (by default, within +-1e12).
  Check& value(const char* field, double v, double lo = -kHuge, double hi = kHuge) {
    if (ok() && !(std::isfinite(v) && v >= lo && v <= hi)) {
      why_ = std::string(field) + ": " + std::to_string(v) + " is not a finite value";
      if (std::isfinite(v)) why_ = std::string(field) + ": " + std::to_string(v) + " is outside [" + num(lo) + ", " + num(hi) + "]";
    }
    return *this;
  }
  /// A value that may be +inf ("none"), never NaN or below lo.
  Check& atLeast(const char* field, double v, double lo) {
    if (ok() && !(v >= lo)) why_ = std::string(field) + ": " + std::to_string(v) + " is not >= " + num(lo);
    return *this;
  }
  Check& that(bool condition, const std::string& why) {
    if (ok() && !condition) why_ = why;
    return *this;
  }
  Check& that(bool condition, const char* why) {
    if (ok() && !condition) why_ = why;
    return *this;
  }
  template <class H>
  Check& header(const H& h) {
    return text("header.frame_id", h.frame_id());
  }
  template <class V>
  Check& vec(const char* field, const V& v) {
    const std::string f = field;
    return value((f + ".x").c_str(), v.x()).value((f + ".y").c_str(), v.y()).value((f + ".z").c_str(), v.z());
  }
  template <class P>
  Check& pose(const char* field, const P& p) {
    const std::string f = field;
    vec((f + ".position").c_str(), p.position());
    const auto& q = p.orientation();
    value((f + ".orientation.w").c_str(), q.w()).value((f + ".orientation.x").c_str(), q.x());
    value((f + ".orientation.y").c_str(), q.y()).value((f + ".orientation.z").c_str(), q.z());
    const double norm = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
    return that(!ok() || std::abs(norm - 1) < 1e-3, f + ".orientation: not a unit quaternion (norm " + num(norm) + ")");
  }
  template <class W>
  Check& waypoints(const char* field, const W& path) {
    const auto bad = firstWhere(path.size(), [&](std::size_t i) {
      const auto& w = path[i];
      return !(finite(w.x()) && finite(w.y()) && finite(w.z()) && finite(w.yaw()) && finite(w.camera_pitch()));
    });
    return that(bad == kNone, std::string(field) + "[" + std::to_string(bad) + "]: a coordinate is not finite");
  }
  /// Lazily: `why` is built only when the condition fails.
  template <class Why>
  Check& unless(bool condition, Why&& why) {
    if (ok() && !condition) why_ = why();
    return *this;
  }
  bool ok() const { return why_.empty(); }
  std::string why() const { return why_; }

 private:
  static std::string num(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  std::string why_;
};

constexpr double kTwoPi = 2 * M_PI;

Check& stats(Check& c, const msgs::mapping::MapStats& s) {
  return c.value("stats.free_m3", s.free_m3(), 0).value("stats.occupied_m3", s.occupied_m3(), 0)
      .value("stats.unknown_m3", s.unknown_m3(), 0);
}

}  // namespace

// The largest sample within the bounds, with room for a header and strings at their bound.
constexpr uint32_t kSmall = 1u << 20;
template <> uint32_t maxWireBytes<msgs::sensor::SegmentedCloud>() { return uint32_t(bounds::kCloudPoints * 15 + kSmall); }
template <> uint32_t maxWireBytes<msgs::sensor::CameraView>() { return kSmall; }
template <> uint32_t maxWireBytes<msgs::mapping::MapUpdate>() { return uint32_t(bounds::kMapKeys * 12 + kSmall); }
template <> uint32_t maxWireBytes<msgs::mapping::MapSnapshot>() { return uint32_t(bounds::kOctreeBytes + kSmall); }
template <> uint32_t maxWireBytes<msgs::semantic::SemanticMesh>() {
  return uint32_t(bounds::kMeshVertices * 24 + bounds::kMeshFaces * (12 + 1 + 4 + 12) + kSmall);
}
template <> uint32_t maxWireBytes<msgs::planner::PlanRequest>() { return kSmall; }
template <> uint32_t maxWireBytes<msgs::planner::PlanResult>() { return uint32_t(bounds::kWaypoints * 40 + kSmall); }
template <> uint32_t maxWireBytes<msgs::vehicle::PathCommand>() { return uint32_t(bounds::kWaypoints * 40 + kSmall); }
template <> uint32_t maxWireBytes<msgs::vehicle::VehicleState>() { return kSmall; }
template <> uint32_t maxWireBytes<msgs::mission::MissionCommand>() { return kSmall; }
template <> uint32_t maxWireBytes<msgs::mission::MissionStatus>() { return 64u << 20; }
template <> uint32_t maxWireBytes<msgs::health::Heartbeat>() { return kSmall; }
template <> uint32_t maxWireBytes<msgs::eval::EvalMetrics>() { return uint32_t(bounds::kSemantics * 24 + kSmall); }
template <> uint32_t maxWireBytes<msgs::sim::Clock>() { return 4096; }

std::string invalid(const msgs::sensor::SegmentedCloud& m) {
  // The points themselves may be NaN or far away: the mapping's cloud filter drops and counts
  // such points one by one (a scan is not thrown away for a few bad returns).
  const std::size_t n = m.semantic().size();
  return Check()
      .header(m.header())
      .size("semantic", n, bounds::kCloudPoints)
      .that(m.xyz().size() == 3 * n, "xyz: " + std::to_string(m.xyz().size()) + " values for " + std::to_string(n) +
                                         " points (expected 3 per point)")
      .that(m.flags().empty() || m.flags().size() == n,
            "flags: " + std::to_string(m.flags().size()) + " for " + std::to_string(n) + " points")
      .pose("sensor_pose", m.sensor_pose())
      .value("max_range", m.max_range(), 0)
      .why();
}

std::string invalid(const msgs::sensor::CameraView& m) {
  return Check()
      .header(m.header())
      .pose("pose", m.pose())
      .value("hfov", m.hfov(), 1e-6, kTwoPi)
      .value("vfov", m.vfov(), 1e-6, M_PI)
      .that(m.width_px() > 0 && m.height_px() > 0, "width_px, height_px: the image has no pixels")
      .value("max_range", m.max_range(), 0)
      .value("min_pitch", m.min_pitch(), -M_PI, M_PI)
      .value("max_pitch", m.max_pitch(), m.min_pitch(), M_PI)
      .why();
}

std::string invalid(const msgs::mapping::MapUpdate& m) {
  Check c;
  c.header(m.header())
      .size("keys", m.keys().size(), bounds::kMapKeys)
      .that(m.log_odds().size() == m.keys().size(), "log_odds: " + std::to_string(m.log_odds().size()) + " for " +
                                                        std::to_string(m.keys().size()) + " keys")
      .value("resolution", m.resolution(), 1e-3, 100);
  const auto bad = firstWhere(m.log_odds().size(), [&](std::size_t i) { return !finite(m.log_odds()[i]); });
  c.unless(bad == kNone, [&] { return "log_odds[" + std::to_string(bad) + "]: not finite"; });
  return stats(c, m.stats()).why();
}

std::string invalid(const msgs::mapping::MapSnapshot& m) {
  Check c;
  c.header(m.header())
      .size("octree", m.octree().size(), bounds::kOctreeBytes)
      .value("resolution", m.resolution(), 1e-3, 100)
      .vec("bounds_min", m.bounds_min())
      .vec("bounds_max", m.bounds_max())
      .that(!c.ok() || (m.bounds_min().x() < m.bounds_max().x() && m.bounds_min().y() < m.bounds_max().y() &&
                        m.bounds_min().z() < m.bounds_max().z()),
            "bounds_min, bounds_max: an empty box");
  return stats(c, m.stats()).why();
}

std::string invalid(const msgs::semantic::SemanticMesh& m) {
  Check c;
  const std::size_t nv = m.vertices().size(), nf = m.faces().size(), ne = m.boundary_edges().size();
  c.header(m.header())
      .text("semantic_class", m.semantic_class())
      .that(m.semantic_id() != 0, "semantic_id: 0 is no semantic")
      .size("vertices", nv, bounds::kMeshVertices)
      .size("faces", nf, bounds::kMeshFaces)
      .that(m.face_inspected().size() == nf, "face_inspected: " + std::to_string(m.face_inspected().size()) +
                                                 " for " + std::to_string(nf) + " faces")
      .that(m.face_best_distance().size() == nf, "face_best_distance: " +
                                                     std::to_string(m.face_best_distance().size()) + " for " +
                                                     std::to_string(nf) + " faces")
      .size("boundary_edges", ne, bounds::kMeshFaces)
      .size("holes", m.holes().size(), bounds::kHoles)
      .value("inspected_area", m.inspected_area(), 0)
      .value("total_area", m.total_area(), 0)
      .pose("bounding_box.pose", m.bounding_box().pose())
      .vec("bounding_box.half_extent", m.bounding_box().half_extent());
  const auto& vs = m.vertices();
  const auto bad_vertex = firstWhere(nv, [&](std::size_t i) {
    return !(finite(vs[i].x()) && finite(vs[i].y()) && finite(vs[i].z()));
  });
  c.unless(bad_vertex == kNone, [&] { return "vertices[" + std::to_string(bad_vertex) + "]: not a finite coordinate"; });
  const auto bad_face = c.ok() ? firstWhere(nf, [&](std::size_t i) {
    const auto& f = m.faces()[i];
    return !(f.v0() < nv && f.v1() < nv && f.v2() < nv);
  }) : kNone;
  c.unless(bad_face == kNone, [&] {
    return "faces[" + std::to_string(bad_face) + "]: a vertex index beyond the " + std::to_string(nv) + " vertices";
  });
  const auto bad_distance = c.ok() ? firstWhere(nf, [&](std::size_t i) {
    const float d = m.face_best_distance()[i];
    return !(d >= 0 && (d <= kHuge || std::isinf(d)));
  }) : kNone;
  c.unless(bad_distance == kNone, [&] {
    return "face_best_distance[" + std::to_string(bad_distance) + "]: not >= 0 (+inf: never seen)";
  });
  const auto bad_edge = c.ok() ? firstWhere(ne, [&](std::size_t i) {
    const auto& e = m.boundary_edges()[i];
    return !(e.v0() < nv && e.v1() < nv && e.face() < nf);
  }) : kNone;
  c.unless(bad_edge == kNone, [&] {
    return "boundary_edges[" + std::to_string(bad_edge) + "]: an index beyond the vertices or faces";
  });
  std::size_t hole_edges = 0;
  for (std::size_t h = 0; h < m.holes().size() && c.ok(); ++h) {
    const auto& hole = m.holes()[h];
    hole_edges += hole.edges().size();
    c.size("holes[].edges (all)", hole_edges, bounds::kMeshFaces)
        .value("holes[].perimeter", hole.perimeter(), 0)
        .vec("holes[].centroid", hole.centroid());
    const auto bad = firstWhere(hole.edges().size(), [&](std::size_t i) { return hole.edges()[i] >= ne; });
    c.unless(bad == kNone, [&] {
      return "holes[" + std::to_string(h) + "].edges[" + std::to_string(bad) + "]: beyond the " + std::to_string(ne) +
             " boundary edges";
    });
  }
  return c.why();
}

std::string invalid(const msgs::planner::PlanRequest& m) {
  return Check()
      .header(m.header())
      .pose("start", m.start())
      .value("time_budget", m.time_budget(), 0)
      .value("mission_time_left", m.mission_time_left())
      .vec("home_position", m.home_position())
      .why();
}

std::string invalid(const msgs::planner::PlanResult& m) {
  return Check()
      .header(m.header())
      .text("reason", m.reason())
      .size("path", m.path().size(), bounds::kWaypoints)
      .waypoints("path", m.path())
      .value("cost", m.cost(), 0)
      .value("gain", m.gain())
      .value("compute_time", m.compute_time(), 0)
      .value("time_to_home", m.time_to_home())
      .why();
}

std::string invalid(const msgs::vehicle::PathCommand& m) {
  return Check()
      .header(m.header())
      .that(m.path_id() > 0 || m.mode() == msgs::vehicle::PATH_HOLD, "path_id: 0 (ids start at 1)")
      .size("waypoints", m.waypoints().size(), bounds::kWaypoints)
      .waypoints("waypoints", m.waypoints())
      .value("max_speed", m.max_speed(), 0)
      .why();
}

std::string invalid(const msgs::vehicle::VehicleState& m) {
  return Check()
      .header(m.header())
      .pose("pose", m.pose())
      .vec("velocity", m.velocity())
      .value("yaw", m.yaw())
      .value("path_progress", m.path_progress(), 0, kShareMax)
      .value("distance_flown", m.distance_flown(), 0)
      .value("camera_pitch", m.camera_pitch(), -M_PI, M_PI)
      .text("note", m.note())
      .why();
}

std::string invalid(const msgs::mission::MissionCommand& m) {
  return Check().header(m.header()).text("issuer", m.issuer()).why();
}

std::string invalid(const msgs::mission::MissionStatus& m) {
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
      .size("compute_time_by_behaviour", m.compute_time_by_behaviour().size(), 16)
      .value("mission_time", m.mission_time(), 0)
      .value("time_budget", m.time_budget(), 0)
      .value("behaviour_time_left", m.behaviour_time_left())
      .value("explored_volume", m.explored_volume(), 0)
      .value("semantic_coverage", m.semantic_coverage(), 0, kShareMax)
      .value("distance_flown", m.distance_flown(), 0)
      .value("planner_compute_time", m.planner_compute_time(), 0)
      .waypoints("flown_path", m.flown_path());
  for (const auto& t : m.timeline()) c.text("timeline[].reason", t.reason());
  for (const auto& s : m.semantics())
    c.text("semantics[].note", s.note()).value("semantics[].coverage", s.coverage(), 0, kShareMax)
        .value("semantics[].time_spent", s.time_spent(), 0);
  for (const auto& h : m.history())
    c.value("history[].mission_time", h.mission_time(), 0).value("history[].semantic_coverage", h.semantic_coverage(), 0, kShareMax)
        .value("history[].explored_volume", h.explored_volume(), 0);
  for (const auto t : m.compute_time_by_behaviour()) c.value("compute_time_by_behaviour[]", t, 0);
  return c.why();
}

std::string invalid(const msgs::health::Heartbeat& m) {
  Check c;
  c.header(m.header())
      .text("service", m.service())
      .that(!m.service().empty(), "service: no name")
      .text("host", m.host())
      .text("status", m.status())
      .text("security", m.security())
      .value("uptime", m.uptime(), 0)
      .value("sensor_lag_mean", m.sensor_lag_mean(), 0)
      .value("sensor_lag_max", m.sensor_lag_max(), 0)
      .size("rejections", m.rejections().size(), bounds::kRejections)
      .size("heard", m.heard().size(), bounds::kHeard);
  for (const auto& r : m.rejections())
    c.text("rejections[].topic", r.topic()).text("rejections[].sender", r.sender()).text("rejections[].last_reason", r.last_reason());
  for (const auto& h : m.heard()) c.text("heard[]", h);
  return c.why();
}

std::string invalid(const msgs::eval::EvalMetrics& m) {
  Check c;
  c.header(m.header())
      .size("semantics", m.semantics().size(), bounds::kSemantics)
      .value("mission_time", m.mission_time(), 0)
      .value("coverage", m.coverage(), 0, kShareMax)
      .value("explored_volume", m.explored_volume(), 0)
      .value("distance_flown", m.distance_flown(), 0);
  for (const auto& s : m.semantics())
    c.value("semantics[].total_area", s.total_area(), 0).value("semantics[].seen_area", s.seen_area(), 0);
  return c.why();
}

std::string invalid(const msgs::sim::Clock& m) {
  return Check().value("real_time_factor", m.real_time_factor(), 0).why();
}

}  // namespace swap::dds
