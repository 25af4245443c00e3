// MissionView's JSON from messages, the command body parser and the report replay, without DDS.
#include "ground/mission_view.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ground/report_loader.hpp"
#include "ground/web_server.hpp"

namespace swap::ground {
namespace {

using nlohmann::json;

msgs::semantic::SemanticMesh triangleMesh(uint16_t id) {
  msgs::semantic::SemanticMesh m;
  m.semantic_id(id);
  m.revision(3);
  for (auto [x, y, z] : {std::tuple{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.5}}) {
    msgs::common::Vec3 v;
    v.x(x), v.y(y), v.z(z);
    m.vertices().push_back(v);
  }
  msgs::semantic::Face f;
  f.v0(0), f.v1(1), f.v2(2);
  m.faces().push_back(f);
  m.face_inspected().push_back(true);
  m.face_best_distance().push_back(1.25f);
  m.total_area(0.5);
  m.inspected_area(0.5);
  return m;
}

TEST(GroundMissionView, StateCarriesTheStatusFields) {
  MissionView view;
  msgs::mission::MissionStatus s;
  s.mode(msgs::mission::MODE_INSPECTION);
  s.active_semantic(2);
  s.mission_time(42.5);
  s.time_budget(600);
  s.semantic_coverage(0.375);
  msgs::mission::SemanticState sem;
  sem.semantic_id(2);
  sem.phase(msgs::mission::SEMANTIC_INSPECTION);
  sem.coverage(0.5);
  s.semantics().push_back(sem);
  msgs::vehicle::Waypoint w;
  w.x(1), w.y(2), w.z(3);
  s.flown_path().push_back(w);
  s.flown_path().push_back(w);
  const auto before = view.versions();
  view.onStatus(s);
  EXPECT_GT(view.versions().state, before.state);
  const auto j = view.state(std::chrono::steady_clock::now());
  EXPECT_EQ(j["mission"]["mode"], "inspection");
  EXPECT_EQ(j["mission"]["active_semantic"], 2);
  EXPECT_DOUBLE_EQ(j["mission"]["semantic_coverage"].get<double>(), 0.375);
  EXPECT_EQ(j["mission"]["semantics"][0]["phase"], "inspection");
  EXPECT_EQ(j["flown_path"].size(), 2u);
  EXPECT_EQ(j["coverage_series"]["mesh"]["0"].size(), 1u);
  EXPECT_EQ(j["coverage_series"]["mesh"]["2"][0][1], 0.5);
  EXPECT_TRUE(j["robot"].is_null());
}

TEST(GroundMissionView, NonFiniteValuesNeverReachTheJson) {
  MissionView view;
  msgs::mission::MissionStatus s;
  s.mission_time(NAN);
  s.semantic_coverage(INFINITY);
  view.onStatus(s);
  msgs::vehicle::VehicleState v;
  v.pose().position().x(NAN);
  view.onVehicle(v);  // dropped: no robot at NaN
  const auto text = view.state(std::chrono::steady_clock::now()).dump();
  const auto j = json::parse(text);
  EXPECT_EQ(j["mission"]["mission_time_s"], 0.0);
  EXPECT_TRUE(j["robot"].is_null());
}

TEST(GroundMissionView, MeshesAreCheckedAndEncoded) {
  MissionView view;
  EXPECT_EQ(view.onMesh(triangleMesh(1)), "");
  auto bad = triangleMesh(2);
  bad.faces()[0].v2(7);
  EXPECT_NE(view.onMesh(bad), "");
  auto short_flags = triangleMesh(3);
  short_flags.face_inspected().clear();
  short_flags.face_inspected().push_back(true);
  short_flags.face_inspected().push_back(false);
  EXPECT_NE(view.onMesh(short_flags), "");
  const auto j = json::parse(view.meshesJson());
  ASSERT_EQ(j["meshes"].size(), 1u);
  const auto& m = j["meshes"][0];
  EXPECT_EQ(m["id"], 1);
  EXPECT_EQ(m["vertices_mm"], json({0, 0, 0, 1000, 0, 0, 0, 1000, 500}));
  EXPECT_EQ(m["faces"], json({0, 1, 2}));
  EXPECT_EQ(m["inspected"], json({1}));
  EXPECT_EQ(m["best_distance_cm"], json({125}));
}

TEST(GroundMissionView, HeartbeatsAgeIntoLost) {
  MissionView view(ViewLimits{400, 1000, 2.0});
  msgs::health::Heartbeat b;
  b.service("swap_mapping");
  b.state(msgs::health::SERVICE_READY);
  const auto t0 = std::chrono::steady_clock::now();
  view.onHeartbeat(b, t0);
  EXPECT_TRUE(view.state(t0 + std::chrono::seconds(1))["services"][0]["alive"].get<bool>());
  EXPECT_FALSE(view.state(t0 + std::chrono::seconds(3))["services"][0]["alive"].get<bool>());
}

TEST(GroundMissionView, SeriesAreThinnedNotCut) {
  MissionView view(ViewLimits{20, 1000, 2.0});
  for (int i = 0; i < 100; ++i) {
    msgs::eval::EvalMetrics m;
    m.mission_time(i);
    m.coverage(i / 100.0);
    view.onMetrics(m);
  }
  const auto series = view.state(std::chrono::steady_clock::now())["coverage_series"]["truth"]["0"];
  EXPECT_LE(series.size(), 20u);
  EXPECT_EQ(series.front()[0], 0.0);
  EXPECT_EQ(series.back()[0], 99.0);
}

TEST(GroundMissionView, OnlyFoundPlansAreShown) {
  MissionView view;
  msgs::planner::PlanResult r;
  r.status(msgs::planner::PLAN_NO_PATH);
  view.onPlan(r);
  EXPECT_TRUE(view.state(std::chrono::steady_clock::now())["planned_path"].is_null());
  r.status(msgs::planner::PLAN_FOUND);
  r.behaviour(msgs::planner::BEHAVIOUR_INSPECTION);
  msgs::vehicle::Waypoint w;
  r.path().push_back(w);
  view.onPlan(r);
  const auto p = view.state(std::chrono::steady_clock::now())["planned_path"];
  EXPECT_EQ(p["behaviour"], "inspection");
  EXPECT_EQ(p["points"].size(), 1u);
}

TEST(GroundMissionView, MapFromSnapshotListsOccupiedVoxels) {
  MissionView view;
  EXPECT_EQ(json::parse(view.mapJson())["ready"], false);
  octomap::OcTree tree(0.2);
  tree.updateNode(octomap::point3d(1.05f, 0.05f, 0.05f), true);
  tree.updateNode(octomap::point3d(2.05f, 0.05f, 0.05f), false);
  msgs::mapping::MapSnapshot s;
  s.seq(1);
  s.resolution(0.2);
  s.bounds_max().x(4), s.bounds_max().y(4), s.bounds_max().z(4);
  s.octree(map::serializeTree(tree));
  EXPECT_EQ(view.onMapSnapshot(s), "");
  const auto j = json::parse(view.mapJson());
  EXPECT_EQ(j["count"], 1);
  EXPECT_EQ(j["voxels_cm"], json({110, 10, 10}));
  s.octree({1, 2, 3});
  s.seq(2);
  EXPECT_NE(view.onMapSnapshot(s), "");  // corrupt: rejected, the map stays
  EXPECT_EQ(json::parse(view.mapJson())["count"], 1);
}

TEST(GroundMissionView, AMapWhoseRootIsOneOccupiedLeafIsCountedNotWalked) {
  // A 17-byte snapshot whose root is an occupied leaf stands for 2^48 voxels: /api/map once
  // looped over each of them, holding the map lock.
  MissionView view;
  const std::string head = "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.2\ndata\n";
  std::vector<uint8_t> stream(head.begin(), head.end());
  const float occupied = 3.5f;
  const auto* bytes = reinterpret_cast<const uint8_t*>(&occupied);
  stream.insert(stream.end(), bytes, bytes + 4);
  stream.push_back(0);  // no children
  msgs::mapping::MapSnapshot s;
  s.seq(1);
  s.resolution(0.2);
  s.bounds_max().x(4), s.bounds_max().y(4), s.bounds_max().z(4);
  s.octree(stream);
  ASSERT_EQ(view.onMapSnapshot(s), "");
  const auto t0 = std::chrono::steady_clock::now();
  const auto j = json::parse(view.mapJson());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_EQ(j["count"].get<uint64_t>(), uint64_t(1) << 48);
  EXPECT_TRUE(j["truncated"].get<bool>());
  EXPECT_EQ(j["voxels_cm"].size(), 3 * ViewLimits{}.max_voxels);
}

TEST(GroundMissionView, InvalidUtf8FromASampleStillGivesValidJson) {
  MissionView view;
  msgs::health::Heartbeat b;
  b.service("swap_\xff\xfe");
  b.status("caf\xc3");
  view.onHeartbeat(b, std::chrono::steady_clock::now());
  const auto text = toJson(view.state(std::chrono::steady_clock::now()));
  EXPECT_NO_THROW(json::parse(text));
  EXPECT_NE(text.find("\xef\xbf\xbd"), std::string::npos);  // U+FFFD in place of the bad bytes
}

TEST(GroundCommandBody, AcceptsOnlyKnownCommands) {
  std::string why;
  EXPECT_EQ(parseCommandBody(R"({"command":"pause"})", why).value_or(""), "pause");
  EXPECT_FALSE(parseCommandBody("{not json", why));
  EXPECT_NE(why.find("not JSON"), std::string::npos);
  EXPECT_FALSE(parseCommandBody(R"({"command":"selfdestruct"})", why));
  EXPECT_FALSE(parseCommandBody(R"({"command":5})", why));
  EXPECT_FALSE(parseCommandBody(R"(["start"])", why));
}

TEST(GroundReportLoader, ReadsWhatIsThereAndNamesWhatIsNot) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / ("swap-ground-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "meshes");
  std::ofstream(dir / "mission.json") << R"({"mode": "done", "mission_time_s": 90, "mesh_coverage": 0.8,
      "semantics": [{"id": 1, "phase": "inspected", "mesh_coverage": 0.8, "holes": 0, "time_spent_s": 10}]})";
  std::ofstream(dir / "path.csv") << "x,y,z,yaw\n0,0,1,0\n1,0,1,0.5\n";
  std::ofstream(dir / "coverage.csv") << "mission_time_s,semantic_coverage_percent,explored_volume_m3\n10,20,5\n90,80,50\n";
  std::ofstream(dir / "timeline.csv") << "mission_time_s,mode,semantic,reason\n0,exploration,0,\"start, by \"\"ground\"\"\"\n";
  std::ofstream(dir / "metrics.csv") << "t,coverage_percent,distance_m,collisions\n1,oops,0,0\n";
  std::ofstream(dir / "meshes" / "semantic_1.ply")
      << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar int vertex_indices\nproperty uchar inspected\nproperty float best_distance\n"
         "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1 0.75\n";
  MissionView view;
  const auto load = loadReport(dir, view);
  EXPECT_EQ(load.problems.size(), 1u);  // metrics.csv
  const auto j = view.state(std::chrono::steady_clock::now());
  EXPECT_EQ(j["source"], "replay");
  EXPECT_EQ(j["mission"]["mode"], "done");
  EXPECT_EQ(j["mission"]["semantics"][0]["phase"], "inspected");
  EXPECT_EQ(j["mission"]["timeline"][0]["reason"], "start, by \"ground\"");
  EXPECT_EQ(j["robot"]["position"][0], 1.0);
  EXPECT_EQ(j["coverage_series"]["mesh"]["0"].size(), 2u);
  const auto meshes = json::parse(view.meshesJson());
  ASSERT_EQ(meshes["meshes"].size(), 1u);
  EXPECT_EQ(meshes["meshes"][0]["best_distance_cm"], json({75}));
  EXPECT_THROW(loadReport(dir / "nope", view), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace swap::ground
