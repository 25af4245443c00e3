#pragma once
// One deterministic, non-trivial sample of every swap message type, for the wire round-trip
// test: the publisher sends these, the checker rebuilds them and compares field by field
// (generated operator==). Values are irregular on purpose (no zeros, distinct per field).

#include <cmath>
#include <cstdint>

#include "swap_msgs/evalPubSubTypes.h"
#include "swap_msgs/healthPubSubTypes.h"
#include "swap_msgs/mapPubSubTypes.h"
#include "swap_msgs/missionPubSubTypes.h"
#include "swap_msgs/plannerPubSubTypes.h"
#include "swap_msgs/semanticPubSubTypes.h"
#include "swap_msgs/sensorPubSubTypes.h"
#include "swap_msgs/simPubSubTypes.h"
#include "swap_msgs/vehiclePubSubTypes.h"

namespace swap::testing {

inline constexpr uint32_t kCloudPoints = 65536;

inline msgs::common::Header header(uint64_t seq) {
  msgs::common::Header h;
  h.stamp_ns(1'700'000'000'123'456'789ull + seq);
  h.frame_id("world");
  h.seq(seq);
  return h;
}

inline msgs::common::Vec3 vec(double a) {
  msgs::common::Vec3 v;
  v.x(a);
  v.y(-2.5 * a + 0.125);
  v.z(a * a + 0.5);
  return v;
}

inline msgs::common::Pose pose(double a) {
  msgs::common::Pose p;
  p.position(vec(a));
  const double half = 0.5 * a;
  p.orientation().w(std::cos(half));
  p.orientation().z(std::sin(half));
  return p;
}

struct SampleSet {
  msgs::sim::Clock clock;
  msgs::vehicle::VehicleState vehicle_state;
  msgs::vehicle::PathCommand path_command;
  msgs::sensor::SegmentedCloud cloud;
  msgs::sensor::CameraView camera;
  msgs::mapping::MapUpdate map_update;
  msgs::mapping::MapSnapshot map_snapshot;
  msgs::semantic::SemanticMesh mesh;
  msgs::planner::PlanRequest plan_request;
  msgs::planner::PlanResult plan_result;
  msgs::mission::MissionCommand mission_command;
  msgs::mission::MissionStatus mission_status;
  msgs::health::Heartbeat heartbeat;
  msgs::eval::EvalMetrics metrics;
};

inline msgs::mapping::MapStats mapStats() {
  msgs::mapping::MapStats s;
  s.free_m3(1234.5);
  s.occupied_m3(67.25);
  s.unknown_m3(20000.125);
  s.integrated_scans(321);
  s.rejected_points(17);
  return s;
}

inline msgs::sim::Clock sampleClock() {
  msgs::sim::Clock c;
  c.time_ns(987'654'321'000ull);
  c.real_time_factor(3.75);
  c.paused(true);
  return c;
}

inline msgs::vehicle::VehicleState sampleVehicleState() {
  msgs::vehicle::VehicleState v;
  v.header(header(2));
  v.pose(pose(0.7));
  v.velocity(vec(1.25));
  v.yaw(0.7);
  v.path_id(42);
  v.path_status(msgs::vehicle::PATH_ACTIVE);
  v.waypoint_index(3);
  v.path_progress(0.375);
  v.distance_flown(512.5);
  v.collisions(2);
  v.camera_pitch(-0.7);
  return v;
}

inline msgs::vehicle::PathCommand samplePathCommand() {
  msgs::vehicle::PathCommand p;
  p.header(header(3));
  p.path_id(43);
  p.mode(msgs::vehicle::PATH_REPLACE);
  for (int i = 0; i < 50; ++i) {
    msgs::vehicle::Waypoint w;
    w.x(0.5 * i);
    w.y(-0.25 * i + 3);
    w.z(1.5 + 0.01 * i);
    w.yaw(0.03 * i - 1);
    w.camera_pitch(-0.02 * i);
    p.waypoints().push_back(w);
  }
  p.max_speed(2.5);
  return p;
}

inline msgs::sensor::SegmentedCloud sampleCloud() {
  msgs::sensor::SegmentedCloud c;
  c.header(header(4));
  c.sensor_pose(pose(1.1));
  c.max_range(50.0f);
  c.xyz().resize(3 * kCloudPoints);
  c.semantic().resize(kCloudPoints);
  c.flags().resize(kCloudPoints);
  for (uint32_t i = 0; i < kCloudPoints; ++i) {
    c.xyz()[3 * i] = 0.001f * static_cast<float>(i);
    c.xyz()[3 * i + 1] = -0.002f * static_cast<float>(i % 977);
    c.xyz()[3 * i + 2] = 0.5f + static_cast<float>(i % 31);
    c.semantic()[i] = static_cast<uint16_t>(i % 7);
    c.flags()[i] = static_cast<uint8_t>(i % 13 == 0 ? msgs::sensor::POINT_NO_RETURN : 0);
  }
  return c;
}

inline msgs::sensor::CameraView sampleCamera() {
  msgs::sensor::CameraView c;
  c.header(header(5));
  c.pose(pose(-0.4));
  c.hfov(2.0943951);
  c.vfov(1.5707963);
  c.width_px(1280);
  c.height_px(960);
  c.max_range(7.0);
  c.min_pitch(-1.5707963);
  c.max_pitch(0.5235988);
  return c;
}

inline msgs::mapping::MapUpdate sampleMapUpdate() {
  msgs::mapping::MapUpdate u;
  u.header(header(6));
  u.seq(77);
  u.resolution(0.2);
  for (uint64_t i = 0; i < 5000; ++i) {
    u.keys().push_back((i * 2654435761ull) & 0xFFFFFFFFFFFFull);
    u.log_odds().push_back(i % 11 == 0 ? -0.4f : 0.85f + 0.001f * static_cast<float>(i));
  }
  u.stats(mapStats());
  return u;
}

inline msgs::mapping::MapSnapshot sampleMapSnapshot() {
  msgs::mapping::MapSnapshot m;
  m.header(header(7));
  m.seq(78);
  m.resolution(0.2);
  m.bounds_min(vec(-1));
  m.bounds_max(vec(40));
  m.bounds_max().y(30);  // a box, as receivers require
  m.octree().resize(300'000);
  for (size_t i = 0; i < m.octree().size(); ++i) m.octree()[i] = static_cast<uint8_t>((i * 31) ^ (i >> 8));
  m.stats(mapStats());
  return m;
}

inline msgs::semantic::SemanticMesh sampleMesh() {
  msgs::semantic::SemanticMesh m;
  m.header(header(8));
  m.semantic_id(5);
  m.semantic_class("storage_tank");
  m.revision(12);
  m.point_count(25000);
  for (int i = 0; i < 2000; ++i) m.vertices().push_back(vec(0.01 * i));
  for (uint32_t i = 0; i + 2 < 2000; ++i) {
    msgs::semantic::Face f;
    f.v0(i);
    f.v1(i + 1);
    f.v2(i + 2);
    m.faces().push_back(f);
    m.face_inspected().push_back(i % 3 == 0);
    m.face_best_distance().push_back(i % 3 == 0 ? 1.5f + 0.001f * static_cast<float>(i) : INFINITY);
  }
  for (uint32_t i = 0; i < 40; ++i) {
    msgs::semantic::Edge e;
    e.v0(i);
    e.v1(i + 1);
    e.face(i);
    m.boundary_edges().push_back(e);
  }
  msgs::semantic::Hole hole;
  hole.edge_count(40);
  hole.perimeter(3.25);
  hole.centroid(vec(2.5));
  for (uint32_t i = 0; i < 40; ++i) hole.edges().push_back(i);
  m.holes().push_back(hole);
  m.bounding_box().pose(pose(0.3));
  m.bounding_box().half_extent(vec(1.75));
  m.inspected_area(12.5);
  m.total_area(80.25);
  return m;
}

inline msgs::planner::PlanRequest samplePlanRequest() {
  msgs::planner::PlanRequest r;
  r.header(header(9));
  r.request_id(1001);
  r.behaviour(msgs::planner::BEHAVIOUR_INSPECTION);
  r.semantic_id(5);
  r.start(pose(0.9));
  r.time_budget(2.5);
  r.mission_time_left(900.5);
  r.home_position(vec(-3.5));
  return r;
}

/// `path`: the path command's waypoints, so the result carries the same path.
inline msgs::planner::PlanResult samplePlanResult(const std::vector<msgs::vehicle::Waypoint>& path) {
  msgs::planner::PlanResult r;
  r.header(header(10));
  r.request_id(1001);
  r.behaviour(msgs::planner::BEHAVIOUR_INSPECTION);
  r.semantic_id(5);
  r.status(msgs::planner::PLAN_NO_PATH);
  r.reason("3 goals unreachable: unknown space around the vessel");
  r.path(path);
  r.cost(33.5);
  r.gain(120.0);
  r.compute_time(0.125);
  r.residual_faces(14);
  r.time_to_home(42.5);
  return r;
}

inline msgs::mission::MissionCommand sampleMissionCommand() {
  msgs::mission::MissionCommand c;
  c.header(header(11));
  c.command_id(7);
  c.kind(msgs::mission::COMMAND_RETURN_HOME);
  c.issuer("swapctl@ground");
  return c;
}

/// `flown_path`: the path command's waypoints, as flown.
inline msgs::mission::MissionStatus sampleMissionStatus(const std::vector<msgs::vehicle::Waypoint>& flown_path) {
  msgs::mission::MissionStatus m;
  m.header(header(12));
  m.mode(msgs::mission::MODE_HOLE_COVERAGE);
  m.active_semantic(3);
  m.mission_time(456.5);
  m.time_budget(1850);
  m.behaviour_time_left(33.25);
  m.explored_volume(15000.5);
  m.semantic_coverage(0.625);
  for (uint16_t id = 1; id <= 6; ++id) {
    msgs::mission::SemanticState st;
    st.semantic_id(id);
    st.phase(static_cast<msgs::mission::SemanticPhase>(id % 5));
    st.coverage(0.1 * id);
    st.holes(id * 2);
    st.time_spent(11.5 * id);
    m.semantics().push_back(st);
    msgs::mission::ModeChange mc;
    mc.time_ns(1'000'000'000ull * id);
    mc.mode(static_cast<msgs::mission::MissionMode>(id));
    mc.semantic_id(id);
    mc.reason("step " + std::to_string(id));
    m.timeline().push_back(mc);
  }
  m.flown_path(flown_path);
  for (int i = 0; i < 20; ++i) {
    msgs::mission::ProgressSample ps;
    ps.mission_time(5.0 * i);
    ps.semantic_coverage(0.01 * i);
    ps.explored_volume(100.5 * i);
    m.history().push_back(ps);
  }
  m.distance_flown(321.25);
  m.planner_compute_time(12.5);
  m.compute_time_by_behaviour({4.5, 0.25, 7.5, 0.25});
  m.detail("hole coverage of semantic 3: 4 boundary edges left");
  return m;
}

inline msgs::health::Heartbeat sampleHeartbeat() {
  msgs::health::Heartbeat h;
  h.header(header(13));
  h.service("swap_sample_service");
  h.pid(4242);
  h.host("robot-1");
  h.state(msgs::health::SERVICE_DEGRADED);
  h.status("integrating 10 Hz, 2 rejected clouds");
  h.uptime(3600.5);
  return h;
}

inline msgs::eval::EvalMetrics sampleMetrics() {
  msgs::eval::EvalMetrics m;
  m.header(header(14));
  m.mission_time(1200.5);
  m.coverage(0.875);
  for (uint16_t id = 1; id <= 6; ++id) {
    msgs::eval::SemanticCoverage c;
    c.semantic_id(id);
    c.total_area(100.0 + id);
    c.seen_area(80.0 + id);
    m.semantics().push_back(c);
  }
  m.explored_volume(20000.25);
  m.distance_flown(1500.75);
  m.collisions(1);
  return m;
}

inline SampleSet makeSamples() {
  SampleSet s;
  s.clock = sampleClock();
  s.vehicle_state = sampleVehicleState();
  s.path_command = samplePathCommand();
  s.cloud = sampleCloud();
  s.camera = sampleCamera();
  s.map_update = sampleMapUpdate();
  s.map_snapshot = sampleMapSnapshot();
  s.mesh = sampleMesh();
  s.plan_request = samplePlanRequest();
  s.plan_result = samplePlanResult(s.path_command.waypoints());
  s.mission_command = sampleMissionCommand();
  s.mission_status = sampleMissionStatus(s.path_command.waypoints());
  s.heartbeat = sampleHeartbeat();
  s.metrics = sampleMetrics();
  return s;
}

}  // namespace swap::testing
