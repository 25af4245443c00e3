#include <gtest/gtest.h>

#include <algorithm>

#include "planner/hole_coverage_planner.hpp"
#include "planner/inspection_planner.hpp"
#include "planner/test_maps.hpp"

namespace swap::planner {
namespace {

using core::Vec3;

// A box mesh, each side split into n x n quads, counter-clockwise seen from outside;
// `skip_side` (0..5 = -x,+x,-y,+y,-z,+z, or -1) leaves one side open (a hole).
SemanticModel boxMesh(const Vec3& lo, const Vec3& hi, int n, int skip_side = -1) {
  SemanticModel s;
  s.id = 7;
  for (int side = 0; side < 6; ++side) {
    if (side == skip_side) continue;
    const int axis = side / 2;
    const bool positive = side % 2;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const uint32_t base = static_cast<uint32_t>(s.vertices.size());
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        Vec3 p;
        p[axis] = positive ? hi[axis] : lo[axis];
        p[u] = lo[u] + (hi[u] - lo[u]) * i / n;
        p[v] = lo[v] + (hi[v] - lo[v]) * j / n;
        s.vertices.push_back(p);
      }
    auto id = [&](int i, int j) { return base + static_cast<uint32_t>(i * (n + 1) + j); };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
        std::array<uint32_t, 3> t1{id(i, j), id(i + 1, j), id(i + 1, j + 1)};
        std::array<uint32_t, 3> t2{id(i, j), id(i + 1, j + 1), id(i, j + 1)};
        if (!positive) {
          std::swap(t1[1], t1[2]);
          std::swap(t2[1], t2[2]);
        }
        s.faces.push_back(t1);
        s.faces.push_back(t2);
      }
  }
  s.inspected.assign(s.faces.size(), 0);
  s.box_pose.position = 0.5 * (lo + hi);
  s.box_half_extent = 0.5 * (hi - lo);
  return s;
}

// Boundary edges: edges used by one face only.
void findBoundary(SemanticModel& s) {
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> uses;
  // Vertices of different sides coincide along the box edges: merge them by position first.
  std::map<std::tuple<long, long, long>, uint32_t> canonical;
  std::vector<uint32_t> remap(s.vertices.size());
  for (uint32_t i = 0; i < s.vertices.size(); ++i) {
    const auto key = std::make_tuple(std::lround(s.vertices[i].x() * 1000), std::lround(s.vertices[i].y() * 1000),
                                     std::lround(s.vertices[i].z() * 1000));
    remap[i] = canonical.emplace(key, i).first->second;
  }
  for (auto& f : s.faces)
    for (auto& i : f) i = remap[i];
  for (uint32_t f = 0; f < s.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = s.faces[f][k], b = s.faces[f][(k + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  for (uint32_t f = 0; f < s.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = s.faces[f][k], b = s.faces[f][(k + 1) % 3];
      if (uses[{std::min(a, b), std::max(a, b)}].size() == 1) s.hole_edges.push_back({a, b, f});
    }
}

// A 12 x 12 x 6 m free room with a 2 x 2 x 2 m box at its centre, raised 1 m.
struct Scene {
  Scene() : tree(0.2) {
    testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 12, 6), false);
    testmaps::fill(tree, Vec3(5, 5, 1), Vec3(7, 7, 3), true);
    grid = std::make_unique<OccupancyGrid>(testmaps::gridOf(tree, bounds));
  }
  octomap::OcTree tree;
  core::Aabb bounds{Vec3(0, 0, 0), Vec3(12, 12, 6)};
  std::unique_ptr<OccupancyGrid> grid;
};

// Whether some viewpoint of the tour inspects face f.
bool tourSees(const InspectionResult& r, const InspectionCamera& cam, const SemanticModel& mesh, size_t f) {
  for (int i : r.viewpoint_indices) {
    const double pitch = r.path.pitches.empty() ? 0.0 : r.path.pitches[i];
    if (cam.sees(r.path.points[i], r.path.yaws[i], pitch, mesh.centroid(f), mesh.normal(f))) return true;
  }
  return false;
}

InspectionParams inspectionParams() {
  InspectionParams p;
  p.camera.l_max = 1.5;
  p.candidate_tours = 4;
  p.cover_share = 1.0;  // every coverable face
  return p;
}

TEST(Inspection, CoverCoversEveryCoverableFaceAndStartsAtTheRobot) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4);
  InspectionPlanner planner(inspectionParams(), CollisionParams{});
  const Vec3 robot(2, 2, 2);
  const auto r = planner.plan(*scene.grid, box, robot, 0.0);
  ASSERT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
  EXPECT_EQ(r.path.points.front(), robot);
  EXPECT_EQ(r.faces_covered + r.residual_faces, r.faces_to_inspect);
  // The four vertical sides are all coverable; only horizontal faces may be residual (a level
  // camera with a 90 deg vertical field of view cannot see a horizontal face under 45 deg).
  size_t vertical = 0;
  for (size_t f = 0; f < box.faces.size(); ++f) vertical += std::abs(box.normal(f).z()) < 0.5;
  EXPECT_GE(r.faces_covered, vertical);
  // Every covered vertical face is seen from some viewpoint of the path.
  InspectionCamera cam = inspectionParams().camera;
  for (size_t f = 0; f < box.faces.size(); ++f) {
    if (std::abs(box.normal(f).z()) >= 0.5) continue;
    EXPECT_TRUE(tourSees(r, cam, box, f)) << "face " << f;
  }
  // The tour is collision-free.
  CollisionChecker checker(*scene.grid, CollisionParams{});
  checker.prepare(scene.bounds, robot);
  EXPECT_TRUE(checker.pathFree(r.path.points));
}

TEST(Inspection, AWallIsCoveredByFewWideViews) {
  // A 10 x 3 m wall face on: a view along the normal at l_max cos(theta_max) inspects a disc of
  // radius l_max sin(theta_max), and discs that tile a plane each cover 2.6 r^2 of it. A 3 m strip
  // and a randomised greedy cover need more, but views sampled at random distances within l_max
  // need 2.5 times as many (50 here), views near the widest distance about 2.2 times (43).
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(16, 8, 6), false);
  testmaps::fill(tree, Vec3(3, 3.8, 1.5), Vec3(13, 4.2, 4.5), true);
  const core::Aabb bounds{Vec3(0, 0, 0), Vec3(16, 8, 6)};
  const auto grid = testmaps::gridOf(tree, bounds);
  auto wall = boxMesh(Vec3(3, 3.8, 1.5), Vec3(13, 4.2, 4.5), 20);
  InspectionParams params = inspectionParams();
  params.cover_share = 0.97;
  const auto r = InspectionPlanner(params, CollisionParams{}).plan(grid, wall, Vec3(1, 1, 3), 0.0);
  ASSERT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
  double covered_side_area = 0;  // the faces of the two long sides the tour's views inspect
  for (size_t f = 0; f < wall.faces.size(); ++f) {
    if (std::abs(wall.normal(f).y()) >= 0.5 && tourSees(r, params.camera, wall, f)) covered_side_area += wall.area(f);
  }
  EXPECT_GT(covered_side_area, 0.9 * 60.0);
  const double disc = std::pow(params.camera.l_max * std::sin(params.camera.theta_max), 2);
  const double ideal_views = covered_side_area / (2.6 * disc);
  EXPECT_LT(double(r.viewpoint_indices.size()), 2.3 * ideal_views) << "ideal " << ideal_views;
}

// swap_sim --describe's sampling (world_check.cpp): a view 0.6 m out along directions up to 43 deg
// off the normal in elevation and azimuth, here through the planner's own collision and camera
// checks on the same grid. True when one of them is free and inspects face f.
bool describeFindsAView(const OccupancyGrid& grid, const CollisionChecker& checker, const InspectionParams& p,
                        const SemanticModel& mesh, uint32_t f) {
  const Vec3 c = mesh.centroid(f), n = mesh.normal(f);
  const double n_el = std::atan2(n.z(), std::hypot(n.x(), n.y()));
  const double n_az = std::hypot(n.x(), n.y()) > 1e-9 ? std::atan2(n.y(), n.x()) : 0.0;
  for (double del : {0, 15, -15, 30, -30, 43, -43})
    for (double daz : {0, 15, -15, 30, -30, 43, -43}) {
      const double el = n_el + core::degToRad(del), az = n_az + core::degToRad(daz);
      const Vec3 eye = c + 0.6 * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      if (!grid.inside(eye) || !checker.pointFree(eye)) continue;
      const Vec3 d = c - eye;
      const double yaw = std::atan2(d.y(), d.x()),
                   pitch = p.camera.clampPitch(std::atan2(d.z(), std::hypot(d.x(), d.y())));
      if (p.camera.sees(eye, yaw, pitch, c, n) && !occluded(grid, eye, c, p.occlusion_end_margin)) return true;
    }
  return false;
}

// A face is judged unreachable only when a search that could find a view has failed: none of the
// faces a residual sweep leaves residual has a view by the describe's sampling. Here the box's -y
// side faces a wall 1 m away under a roof, a tunnel open at both ends: a robot fits in it only
// within 0.7 m of the side, where views near the widest footprint (1.06 m out) collide, and views
// in its middle are more than an edge away from any roadmap vertex outside.
TEST(Inspection, NoFaceIsResidualThatTheDescribesSamplingViews) {
  Scene scene;
  testmaps::fill(scene.tree, Vec3(3.5, 3.8, 0), Vec3(8.5, 4, 6), true);    // the wall
  testmaps::fill(scene.tree, Vec3(3.5, 4, 3.2), Vec3(8.5, 5, 3.4), true);  // the roof
  testmaps::fill(scene.tree, Vec3(3.5, 4, 0), Vec3(8.5, 5, 0.8), true);    // its floor
  const auto grid = testmaps::gridOf(scene.tree, scene.bounds);
  const auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 6);
  InspectionParams params = inspectionParams();
  params.camera.min_pitch = -M_PI / 2;  // a gimbal: the top is inspectable too
  params.camera.max_pitch = M_PI / 6;
  CollisionChecker checker(grid, CollisionParams{});
  const Vec3 robot(2, 2, 2);
  checker.prepare(scene.bounds, robot);
  size_t corridor_faces = 0, viewable = 0;
  for (uint32_t f = 0; f < box.faces.size(); ++f) {
    corridor_faces += box.normal(f).y() < -0.9;
    viewable += describeFindsAView(grid, checker, params, box, f);
  }
  for (const int effort : {1, 2}) {
    const auto r = InspectionPlanner(params, CollisionParams{})
                       .plan(grid, box, robot, 0.0, std::chrono::steady_clock::time_point::max(), effort);
    ASSERT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
    size_t wrong = 0;
    for (uint32_t f : r.residual) wrong += describeFindsAView(grid, checker, params, box, f);
    EXPECT_EQ(wrong, 0u) << "effort " << effort << ": of " << r.residual.size() << " residual faces (" << corridor_faces
                         << " face the wall, " << viewable << " of " << box.faces.size()
                         << " viewable by the describe)";
  }
}

TEST(Inspection, AGimbalLetsTheCameraInspectTopFaces) {
  InspectionCamera cam;
  cam.l_max = 1.5;
  const Vec3 top_centre(0, 0, 0), up(0, 0, 1), eye(0.3, 0, 1.0);
  EXPECT_FALSE(cam.sees(eye, M_PI, 0.0, top_centre, up));                   // level: outside the frustum
  EXPECT_FALSE(cam.sees(eye, M_PI, cam.clampPitch(-1.2), top_centre, up));  // no gimbal: clamped to 0
  cam.min_pitch = -M_PI / 2;
  cam.max_pitch = M_PI / 6;
  EXPECT_TRUE(cam.sees(eye, M_PI, cam.clampPitch(-1.2), top_centre, up));
  // A box whose top is only inspectable looking down: with the gimbal the planner covers it.
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4);
  auto params = inspectionParams();
  params.camera.min_pitch = -M_PI / 2;
  params.camera.max_pitch = M_PI / 6;
  InspectionPlanner planner(params, CollisionParams{});
  const auto r = planner.plan(*scene.grid, box, Vec3(2, 2, 2), 0.0);
  ASSERT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
  size_t top = 0, top_seen = 0;
  for (size_t f = 0; f < box.faces.size(); ++f) {
    if (box.normal(f).z() < 0.9) continue;
    ++top;
    bool seen = false;
    for (int i : r.viewpoint_indices)
      seen = seen ||
             params.camera.sees(r.path.points[i], r.path.yaws[i], r.path.pitches[i], box.centroid(f), box.normal(f));
    top_seen += seen;
  }
  ASSERT_GT(top, 0u);
  EXPECT_EQ(top_seen, top);
  ASSERT_EQ(r.path.pitches.size(), r.path.points.size());
}

TEST(Inspection, APartialCoverNeedsFewerViewpoints) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4);
  auto full = inspectionParams(), partial = inspectionParams();
  partial.cover_share = 0.7;
  const auto a = InspectionPlanner(full, CollisionParams{}).plan(*scene.grid, box, Vec3(2, 2, 2), 0.0);
  const auto b = InspectionPlanner(partial, CollisionParams{}).plan(*scene.grid, box, Vec3(2, 2, 2), 0.0);
  ASSERT_EQ(a.outcome, PlanOutcome::kFound);
  ASSERT_EQ(b.outcome, PlanOutcome::kFound);
  EXPECT_LT(b.viewpoint_indices.size(), a.viewpoint_indices.size());
  EXPECT_GE(double(b.faces_covered), 0.6 * double(a.faces_covered));
}

TEST(Inspection, ADeadlineBoundsTheCandidateTours) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4);
  InspectionPlanner planner(inspectionParams(), CollisionParams{});
  const auto all = planner.plan(*scene.grid, box, Vec3(2, 2, 2), 0.0);
  EXPECT_EQ(all.candidate_tours, inspectionParams().candidate_tours);
  const auto rushed = planner.plan(*scene.grid, box, Vec3(2, 2, 2), 0.0, std::chrono::steady_clock::now());
  ASSERT_EQ(rushed.outcome, PlanOutcome::kFound) << rushed.reason;
  EXPECT_EQ(rushed.candidate_tours, 1);
}

TEST(Inspection, TheCheapestOfTheCandidateToursIsReturned) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4);
  auto params = inspectionParams();
  params.candidate_tours = 10;
  InspectionPlanner planner(params, CollisionParams{});
  const auto r = planner.plan(*scene.grid, box, Vec3(2, 2, 2), 0.0);
  ASSERT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
  ASSERT_EQ(r.candidate_costs.size(), 10u);
  const auto cheapest = std::min_element(r.candidate_costs.begin(), r.candidate_costs.end());
  // The randomised covers give tours of different costs, so picking any but the cheapest shows.
  EXPECT_LT(*cheapest, *std::max_element(r.candidate_costs.begin(), r.candidate_costs.end()));
  EXPECT_EQ(r.chosen_tour, int(cheapest - r.candidate_costs.begin()));
  EXPECT_DOUBLE_EQ(r.cost_s, *cheapest);
}

TEST(Inspection, AFewFacesLeftAreNotWorthATour) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4);
  for (size_t f = 0; f < box.faces.size(); ++f) box.inspected[f] = f % 200 != 0;  // 0.5 % left
  const auto r = InspectionPlanner(inspectionParams(), CollisionParams{}).plan(*scene.grid, box, Vec3(2, 2, 2), 0.0);
  EXPECT_EQ(r.outcome, PlanOutcome::kNoGain) << r.reason;
  EXPECT_NE(r.reason.find("not worth a tour"), std::string::npos);
}

TEST(Inspection, AResidualSweepFliesForTheFewFacesLeft) {
  // What a normal plan leaves (not worth a tour) is all a sweep is for: the mission has time left.
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4);
  for (size_t f = 0; f < box.faces.size(); ++f) box.inspected[f] = f % 200 != 0;
  const auto deadline = std::chrono::steady_clock::time_point::max();
  const auto r = InspectionPlanner(inspectionParams(), CollisionParams{})
                     .plan(*scene.grid, box, Vec3(2, 2, 2), 0.0, deadline, /*effort=*/1);
  ASSERT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
  EXPECT_EQ(r.faces_covered + r.residual_faces, r.faces_to_inspect);  // every coverable face: cover_share 1
  EXPECT_GT(r.faces_covered, 0u);
}

TEST(Inspection, InspectedFacesAreNotPlannedFor) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 2);
  box.inspected.assign(box.faces.size(), 1);
  InspectionPlanner planner(inspectionParams(), CollisionParams{});
  EXPECT_EQ(planner.plan(*scene.grid, box, Vec3(2, 2, 2), 0).outcome, PlanOutcome::kNoGain);
}

TEST(Inspection, SealedOffSemanticIsResidual) {
  // Only a small pocket around the robot is free: no collision-free viewpoint sees the box.
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 12, 6), true);
  testmaps::fill(tree, Vec3(1, 1, 1), Vec3(3, 3, 3), false);
  const core::Aabb bounds{Vec3(0, 0, 0), Vec3(12, 12, 6)};
  const auto grid = testmaps::gridOf(tree, bounds);
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 2);
  InspectionPlanner planner(inspectionParams(), CollisionParams{});
  const auto r = planner.plan(grid, box, Vec3(2, 2, 2), 0);
  EXPECT_EQ(r.outcome, PlanOutcome::kNoGain) << r.reason;
  EXPECT_EQ(r.residual_faces, r.faces_to_inspect);
}

TEST(Inspection, CutOffRobotIsNoPath) {
  // The box stands in free space, but the robot is walled in far from it: try again later.
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 12, 6), false);
  testmaps::fill(tree, Vec3(5, 5, 1), Vec3(7, 7, 3), true);
  testmaps::fill(tree, Vec3(10, 10, 3), Vec3(12, 12, 6), true);
  testmaps::fill(tree, Vec3(10.6, 10.6, 4.2), Vec3(11.4, 11.4, 5.0), false);
  const core::Aabb bounds{Vec3(0, 0, 0), Vec3(12, 12, 6)};
  const auto grid = testmaps::gridOf(tree, bounds);
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 2);
  InspectionPlanner planner(inspectionParams(), CollisionParams{});
  const auto r = planner.plan(grid, box, Vec3(11, 11, 4.6), 0);
  EXPECT_EQ(r.outcome, PlanOutcome::kNoPath) << r.reason;
}

// Found by a default-world mission (seed 1): a robot whose own box looked blocked after the map
// grew around it could not join the roadmap (neither by an edge to it nor by OMPL), and every
// inspection plan failed with 428 s of the mission left.
TEST(Inspection, ABlockedRobotBacksAwayOntoTheRoadmap) {
  Scene scene;
  testmaps::fill(scene.tree, Vec3(1.4, 2.2, 0), Vec3(2.6, 2.6, 6), true);  // a pillar by the robot
  const auto grid = testmaps::gridOf(scene.tree, scene.bounds);
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 2);
  const Vec3 robot(2, 1.95, 2);  // its inflated box reaches into the pillar
  CollisionChecker checker(grid, CollisionParams{});
  checker.prepare(scene.bounds, robot);
  ASSERT_FALSE(checker.pointFree(robot));
  InspectionPlanner planner(inspectionParams(), CollisionParams{});
  const auto r = planner.plan(grid, box, robot, 0.0);
  ASSERT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
  EXPECT_EQ(r.path.points.front(), robot);
  EXPECT_TRUE(checker.pathFree(r.path.points));
  // Only the first escape radius is exempt: past it the first leg is free by the strict rules (from
  // a pose that is not the robot's), and so is every later waypoint.
  const auto& pts = r.path.points;
  ASSERT_GE(pts.size(), 2u);
  const double escape = CollisionParams{}.margin + scene.tree.getResolution();
  const Vec3 out = robot + (pts[1] - robot).normalized() * (escape + CollisionParams{}.step);
  EXPECT_TRUE(checker.pointFree(out)) << out.transpose();
  EXPECT_TRUE(checker.segmentFree(out, pts[1]));
  for (size_t i = 1; i < pts.size(); ++i) EXPECT_TRUE(checker.pointFree(pts[i])) << i;
}

TEST(Inspection, MalformedMeshIsRejected) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 2);
  box.faces[0][1] = 99999;
  InspectionPlanner planner(inspectionParams(), CollisionParams{});
  const auto r = planner.plan(*scene.grid, box, Vec3(2, 2, 2), 0);
  EXPECT_EQ(r.outcome, PlanOutcome::kNoPath);
  EXPECT_NE(r.reason.find("out of range"), std::string::npos);
}

TEST(HoleCoverage, ViewpointSeesTheKnownHole) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4, /*skip_side=*/1);  // +x side open
  findBoundary(box);
  ASSERT_FALSE(box.hole_edges.empty());
  HoleCoverageParams params;
  HoleCoveragePlanner planner(params, CollisionParams{});
  const auto r = planner.plan(*scene.grid, box, Vec3(10, 6, 2), M_PI);
  ASSERT_EQ(r.outcome, PlanOutcome::kFound) << r.reason;
  EXPECT_GT(r.viewpoint.x(), 7.0);  // in front of the open side
  EXPECT_GT(r.edges_served, 0u);
  // The angle rule: the viewpoint serves edges with theta_v below theta_H_max.
  size_t within = 0;
  for (const auto& e : box.hole_edges) within += holeViewingAngle(box, e, r.viewpoint) < params.theta_h_max;
  EXPECT_GE(within, r.edges_served);
  EXPECT_LE(r.selected_viewpoints, r.edges_with_viewpoint);
  CollisionChecker checker(*scene.grid, CollisionParams{});
  checker.prepare(scene.bounds, Vec3(10, 6, 2));
  EXPECT_TRUE(checker.pathFree(r.path.points));
}

TEST(HoleCoverage, ViewingAngleIsMeasuredFromTheTangentIntoTheHole) {
  auto box = boxMesh(Vec3(0, 0, 0), Vec3(2, 2, 2), 1, 1);
  findBoundary(box);
  // Every boundary edge lies on x = 2; the tangent of its face points to +x.
  for (const auto& e : box.hole_edges) {
    const Vec3 mid = 0.5 * (box.vertices[e.v0] + box.vertices[e.v1]);
    EXPECT_NEAR(holeViewingAngle(box, e, mid + Vec3(3, 0, 0)), 0.0, 1e-9);
    EXPECT_NEAR(holeViewingAngle(box, e, mid - Vec3(3, 0, 0)), M_PI, 1e-9);
  }
}

TEST(HoleCoverage, ClosedMeshHasNothingToDo) {
  Scene scene;
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 2);
  findBoundary(box);
  EXPECT_TRUE(box.hole_edges.empty());
  HoleCoveragePlanner planner(HoleCoverageParams{}, CollisionParams{});
  EXPECT_EQ(planner.plan(*scene.grid, box, Vec3(2, 2, 2), 0).outcome, PlanOutcome::kNoGain);
}

TEST(HoleCoverage, ViewpointsMustConnectToTheGraph) {
  // The hole faces a wall pocket the robot cannot reach: viewpoints there are discarded.
  octomap::OcTree tree(0.2);
  testmaps::fill(tree, Vec3(0, 0, 0), Vec3(12, 12, 6), false);
  testmaps::fill(tree, Vec3(5, 5, 1), Vec3(7, 7, 3), true);
  testmaps::fill(tree, Vec3(7.0, 0, 0), Vec3(12, 12, 6), true);  // solid beyond the open side
  const core::Aabb bounds{Vec3(0, 0, 0), Vec3(12, 12, 6)};
  const auto grid = testmaps::gridOf(tree, bounds);
  auto box = boxMesh(Vec3(5, 5, 1), Vec3(7, 7, 3), 4, 1);
  findBoundary(box);
  HoleCoveragePlanner planner(HoleCoverageParams{}, CollisionParams{});
  const auto r = planner.plan(grid, box, Vec3(2, 2, 2), 0);
  EXPECT_NE(r.outcome, PlanOutcome::kFound);
}

}  // namespace
}  // namespace swap::planner
