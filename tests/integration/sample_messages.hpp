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

inline SampleSet makeSamples() {
  SampleSet s;
  s.clock.time_ns(987'654'321'000ull);
  s.clock.real_time_factor(3.75);
  s.clock.paused(true);

  s.vehicle_state.header(header(2));
  s.vehicle_state.pose(pose(0.7));
  s.vehicle_state.velocity(vec(1.25));
  s.vehicle_state.yaw(0.7);
  s.vehicle_state.path_id(42);
  s.vehicle_state.path_status(msgs::vehicle::PATH_ACTIVE);
  s.vehicle_state.waypoint_index(3);
  s.vehicle_state.path_progress(0.375);
  s.vehicle_state.distance_flown(512.5);
  s.vehicle_state.collisions(2);
  s.vehicle_state.camera_pitch(-0.7);

  s.path_command.header(header(3));
  s.path_command.path_id(43);
  s.path_command.mode(msgs::vehicle::PATH_REPLACE);
  for (int i = 0; i < 50; ++i) {
    msgs::vehicle::Waypoint w;
    w.x(0.5 * i);
    w.y(-0.25 * i + 3);
    w.z(1.5 + 0.01 * i);
    w.yaw(0.03 * i - 1);
    w.camera_pitch(-0.02 * i);
    s.path_command.waypoints().push_back(w);
  }
  s.path_command.max_speed(2.5);

  s.cloud.header(header(4));
  s.cloud.sensor_pose(pose(1.1));
  s.cloud.max_range(50.0f);
  s.cloud.xyz().resize(3 * kCloudPoints);
  s.cloud.semantic().resize(kCloudPoints);
  s.cloud.flags().resize(kCloudPoints);
  for (uint32_t i = 0; i < kCloudPoints; ++i) {
    s.cloud.xyz()[3 * i] = 0.001f * static_cast<float>(i);
    s.cloud.xyz()[3 * i + 1] = -0.002f * static_cast<float>(i % 977);
    s.cloud.xyz()[3 * i + 2] = 0.5f + static_cast<float>(i % 31);
    s.cloud.semantic()[i] = static_cast<uint16_t>(i % 7);
    s.cloud.flags()[i] = static_cast<uint8_t>(i % 13 == 0 ? msgs::sensor::POINT_NO_RETURN : 0);
  }

  s.camera.header(header(5));
  s.camera.pose(pose(-0.4));
  s.camera.hfov(2.0943951);
  s.camera.vfov(1.5707963);
  s.camera.width_px(1280);
  s.camera.height_px(960);
  s.camera.max_range(7.0);
  s.camera.min_pitch(-1.5707963);
  s.camera.max_pitch(0.5235988);

  s.map_update.header(header(6));
  s.map_update.seq(77);
  s.map_update.resolution(0.2);
  for (uint64_t i = 0; i < 5000; ++i) {
    s.map_update.keys().push_back((i * 2654435761ull) & 0xFFFFFFFFFFFFull);
    s.map_update.log_odds().push_back(i % 11 == 0 ? -0.4f : 0.85f + 0.001f * static_cast<float>(i));
  }
  s.map_update.stats(mapStats());

  s.map_snapshot.header(header(7));
  s.map_snapshot.seq(78);
  s.map_snapshot.resolution(0.2);
  s.map_snapshot.bounds_min(vec(-1));
  s.map_snapshot.bounds_max(vec(40));
  s.map_snapshot.bounds_max().y(30);  // a box, as receivers require
  s.map_snapshot.octree().resize(300'000);
  for (size_t i = 0; i < s.map_snapshot.octree().size(); ++i)
    s.map_snapshot.octree()[i] = static_cast<uint8_t>((i * 31) ^ (i >> 8));
  s.map_snapshot.stats(mapStats());

  s.mesh.header(header(8));
  s.mesh.semantic_id(5);
  s.mesh.semantic_class("storage_tank");
  s.mesh.revision(12);
  s.mesh.point_count(25000);
  for (int i = 0; i < 2000; ++i) s.mesh.vertices().push_back(vec(0.01 * i));
  for (uint32_t i = 0; i + 2 < 2000; ++i) {
    msgs::semantic::Face f;
    f.v0(i);
    f.v1(i + 1);
    f.v2(i + 2);
    s.mesh.faces().push_back(f);
    s.mesh.face_inspected().push_back(i % 3 == 0);
    s.mesh.face_best_distance().push_back(i % 3 == 0 ? 1.5f + 0.001f * static_cast<float>(i) : INFINITY);
  }
  for (uint32_t i = 0; i < 40; ++i) {
    msgs::semantic::Edge e;
    e.v0(i);
    e.v1(i + 1);
    e.face(i);
    s.mesh.boundary_edges().push_back(e);
  }
  msgs::semantic::Hole hole;
  hole.edge_count(40);
  hole.perimeter(3.25);
  hole.centroid(vec(2.5));
  for (uint32_t i = 0; i < 40; ++i) hole.edges().push_back(i);
  s.mesh.holes().push_back(hole);
  s.mesh.bounding_box().pose(pose(0.3));
  s.mesh.bounding_box().half_extent(vec(1.75));
  s.mesh.inspected_area(12.5);
  s.mesh.total_area(80.25);

  s.plan_request.header(header(9));
  s.plan_request.request_id(1001);
  s.plan_request.behaviour(msgs::planner::BEHAVIOUR_INSPECTION);
  s.plan_request.semantic_id(5);
  s.plan_request.start(pose(0.9));
  s.plan_request.time_budget(2.5);
  s.plan_request.mission_time_left(900.5);
  s.plan_request.home_position(vec(-3.5));

  s.plan_result.header(header(10));
  s.plan_result.request_id(1001);
  s.plan_result.behaviour(msgs::planner::BEHAVIOUR_INSPECTION);
  s.plan_result.semantic_id(5);
  s.plan_result.status(msgs::planner::PLAN_NO_PATH);
  s.plan_result.reason("3 goals unreachable: unknown space around the vessel");
  s.plan_result.path(s.path_command.waypoints());
  s.plan_result.cost(33.5);
  s.plan_result.gain(120.0);
  s.plan_result.compute_time(0.125);
  s.plan_result.residual_faces(14);
  s.plan_result.time_to_home(42.5);

  s.mission_command.header(header(11));
  s.mission_command.command_id(7);
  s.mission_command.kind(msgs::mission::COMMAND_RETURN_HOME);
  s.mission_command.issuer("swapctl@ground");

  s.mission_status.header(header(12));
  s.mission_status.mode(msgs::mission::MODE_HOLE_COVERAGE);
  s.mission_status.active_semantic(3);
  s.mission_status.mission_time(456.5);
  s.mission_status.time_budget(1850);
  s.mission_status.behaviour_time_left(33.25);
  s.mission_status.explored_volume(15000.5);
  s.mission_status.semantic_coverage(0.625);
  for (uint16_t id = 1; id <= 6; ++id) {
    msgs::mission::SemanticState st;
    st.semantic_id(id);
    st.phase(static_cast<msgs::mission::SemanticPhase>(id % 5));
    st.coverage(0.1 * id);
    st.holes(id * 2);
    st.time_spent(11.5 * id);
    s.mission_status.semantics().push_back(st);
    msgs::mission::ModeChange mc;
    mc.time_ns(1'000'000'000ull * id);
    mc.mode(static_cast<msgs::mission::MissionMode>(id));
    mc.semantic_id(id);
    mc.reason("step " + std::to_string(id));
    s.mission_status.timeline().push_back(mc);
  }
  s.mission_status.flown_path(s.path_command.waypoints());
  for (int i = 0; i < 20; ++i) {
    msgs::mission::ProgressSample ps;
    ps.mission_time(5.0 * i);
    ps.semantic_coverage(0.01 * i);
    ps.explored_volume(100.5 * i);
    s.mission_status.history().push_back(ps);
  }
  s.mission_status.distance_flown(321.25);
  s.mission_status.planner_compute_time(12.5);
  s.mission_status.compute_time_by_behaviour({4.5, 0.25, 7.5, 0.25});
  s.mission_status.detail("hole coverage of semantic 3: 4 boundary edges left");

  s.heartbeat.header(header(13));
  s.heartbeat.service("swap_sample_service");
  s.heartbeat.pid(4242);
  s.heartbeat.host("robot-1");
  s.heartbeat.state(msgs::health::SERVICE_DEGRADED);
  s.heartbeat.status("integrating 10 Hz, 2 rejected clouds");
  s.heartbeat.uptime(3600.5);

  s.metrics.header(header(14));
  s.metrics.mission_time(1200.5);
  s.metrics.coverage(0.875);
  for (uint16_t id = 1; id <= 6; ++id) {
    msgs::eval::SemanticCoverage c;
    c.semantic_id(id);
    c.total_area(100.0 + id);
    c.seen_area(80.0 + id);
    s.metrics.semantics().push_back(c);
  }
  s.metrics.explored_volume(20000.25);
  s.metrics.distance_flown(1500.75);
  s.metrics.collisions(1);
  return s;
}

}  // namespace swap::testing
