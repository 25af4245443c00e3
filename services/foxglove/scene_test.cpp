#include "foxglove/scene.hpp"

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <cstring>

#include "foxglove_msgs/foxglovePubSubTypes.h"

namespace swap::foxglove {
namespace {

msgs::semantic::SemanticMesh twoFaces() {
  msgs::semantic::SemanticMesh m;
  m.semantic_id(7);
  m.revision(3);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}}) {
    msgs::common::Vec3 v;
    v.x(x), v.y(y), v.z(2.0);
    m.vertices().push_back(v);
  }
  msgs::semantic::Face a, b;
  a.v0(0), a.v1(1), a.v2(2);
  b.v0(1), b.v1(3), b.v2(2);
  m.faces() = {a, b};
  m.face_inspected({true, false});
  m.inspected_area(0.5), m.total_area(1.0);
  return m;
}

TEST(Scene, AMeshIsATriangleListColouredByInspectionState) {
  const auto e = meshEntity(twoFaces(), 1'500'000'000ull);
  EXPECT_EQ(e.id(), "semantic/7");
  EXPECT_EQ(e.frame_id(), kWorldFrame);
  EXPECT_EQ(e.timestamp().sec(), 1u);
  EXPECT_EQ(e.timestamp().nsec(), 500'000'000u);
  ASSERT_EQ(e.triangles().size(), 1u);
  const auto& t = e.triangles()[0];
  ASSERT_EQ(t.points().size(), 6u);
  ASSERT_EQ(t.colors().size(), 6u);
  EXPECT_DOUBLE_EQ(t.points()[3].x(), 1.0);  // the second face starts at vertex 1
  EXPECT_GT(t.colors()[0].g(), t.colors()[0].r());  // inspected: green
  EXPECT_NEAR(t.colors()[3].r(), t.colors()[3].g(), 1e-9);  // pending: grey
  EXPECT_DOUBLE_EQ(t.pose().orientation().w(), 1.0);
  ASSERT_EQ(e.metadata().size(), 1u);
  EXPECT_EQ(e.metadata()[0].value().substr(0, 3), "0.5");
}

TEST(Scene, FacesWithIndicesOutsideTheVerticesAreLeftOut) {
  auto m = twoFaces();
  m.faces()[1].v1(99);
  EXPECT_EQ(meshEntity(m, 0).triangles()[0].points().size(), 3u);
}

TEST(Scene, FramesCarryThePoseAndTheFrustumFitsTheFieldOfView) {
  msgs::sensor::CameraView v;
  v.pose().position().x(1), v.pose().position().y(2), v.pose().position().z(3);
  v.pose().orientation().w(std::cos(0.25)), v.pose().orientation().z(std::sin(0.25));
  v.hfov(M_PI / 2), v.vfov(M_PI / 3), v.max_range(2.0);
  const auto t = cameraFrame(v, 42);
  EXPECT_EQ(t.parent_frame_id(), kWorldFrame);
  EXPECT_EQ(t.child_frame_id(), kCameraFrame);
  EXPECT_DOUBLE_EQ(t.translation().z(), 3.0);
  EXPECT_DOUBLE_EQ(t.rotation().z(), std::sin(0.25));
  const auto f = frustumEntity(v, 42);
  EXPECT_EQ(f.frame_id(), kCameraFrame);
  ASSERT_EQ(f.lines().size(), 1u);
  const auto& pts = f.lines()[0].points();
  ASSERT_EQ(pts.size(), 16u);  // 4 edges from the apex, 4 around the far rectangle
  EXPECT_NEAR(pts[1].x(), 2.0, 1e-12);
  EXPECT_NEAR(pts[1].y(), 2.0, 1e-12);                    // 2 m tan(45 deg)
  EXPECT_NEAR(pts[1].z(), 2.0 * std::tan(M_PI / 6), 1e-12);
}

TEST(Scene, PathsAreTheFlownTrajectoryAndThePlannedOne) {
  msgs::mission::MissionStatus s;
  msgs::vehicle::Waypoint w;
  w.x(1), w.y(2), w.z(3);
  s.flown_path({w, w});
  const auto u = pathsUpdate(s, {w}, 0);
  ASSERT_EQ(u.entities().size(), 2u);
  EXPECT_EQ(u.entities()[0].id(), "path/flown");
  EXPECT_EQ(u.entities()[0].lines()[0].points().size(), 2u);
  EXPECT_EQ(u.entities()[1].id(), "path/planned");
  EXPECT_EQ(u.entities()[1].lines()[0].type(), ::foxglove::LINE_STRIP);
}

TEST(Scene, TheOccupiedCloudHoldsEveryOccupiedVoxelUpToItsLimit) {
  octomap::OcTree tree(0.5);
  tree.updateNode(octomap::point3d(1.1, 1.1, 1.1), true);
  tree.updateNode(octomap::point3d(-2.1, 0.3, 0.6), true);
  tree.updateNode(octomap::point3d(3.0, 3.0, 3.0), false);
  auto c = occupiedCloud(tree, 100, 0);
  ASSERT_EQ(c.fields().size(), 3u);
  EXPECT_EQ(c.point_stride(), 12u);
  ASSERT_EQ(c.data().size(), 24u);
  float first[3];
  std::memcpy(first, c.data().data(), sizeof first);
  EXPECT_TRUE(std::abs(first[0] - 1.25f) < 1e-6 || std::abs(first[0] + 2.25f) < 1e-6);  // a voxel's centre
  EXPECT_EQ(occupiedCloud(tree, 1, 0).data().size(), 12u);
}

TEST(Scene, SceneBytesDecodeWithTheirOwnType) {
  ::foxglove::SceneUpdate u;
  u.entities().push_back(meshEntity(twoFaces(), 5));
  const auto bytes = cdrBytes<::foxglove::SceneUpdatePubSubType>(u);
  ASSERT_GT(bytes.size(), 4u);
  EXPECT_EQ(bytes[0], 0);
  EXPECT_EQ(bytes[1], 1);  // CDR little-endian, the `cdr` message encoding's framing
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  ::foxglove::SceneUpdatePubSubType type;
  ::foxglove::SceneUpdate back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back.entities()[0].triangles()[0].points().size(), 6u);
}

}  // namespace
}  // namespace swap::foxglove
