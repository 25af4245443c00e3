#include "foxglove/scene_builder.hpp"

#include <gtest/gtest.h>

namespace swap::foxglove {
namespace {

enum { kMeshes, kPaths, kCamera, kMap, kTf };
const std::vector<bool> kAll(5, true);

msgs::semantic::SemanticMesh mesh(uint16_t id, uint64_t revision) {
  msgs::semantic::SemanticMesh m;
  m.semantic_id(id);
  m.revision(revision);
  msgs::common::Vec3 v;
  m.vertices({v, v, v});
  msgs::semantic::Face f;
  f.v0(0), f.v1(1), f.v2(2);
  m.faces({f});
  m.face_inspected({false});
  return m;
}

std::size_t count(const std::vector<SceneBuilder::Message>& out, std::size_t channel) {
  std::size_t n = 0;
  for (const auto& m : out) n += m.channel == channel && !m.bytes.empty();
  return n;
}

TEST(SceneBuilder, MeshesGoOutWhenTheyChangeAndAgainAfterTheResendPeriod) {
  SceneParams p;
  p.mesh_resend_s = 3600;
  SceneBuilder b(p);
  EXPECT_TRUE(b.step(1, kAll).empty());  // nothing known yet
  b.onMesh(mesh(1, 1));
  b.onMesh(mesh(2, 1));
  EXPECT_EQ(count(b.step(2, kAll), kMeshes), 1u);  // one update with both (the first step resends all)
  EXPECT_EQ(count(b.step(3, kAll), kMeshes), 0u);  // unchanged
  b.onMesh(mesh(2, 2));
  EXPECT_EQ(count(b.step(4, kAll), kMeshes), 1u);
  EXPECT_EQ(count(b.step(5, std::vector<bool>(5, false)), kMeshes), 0u);  // nobody listens
}

TEST(SceneBuilder, FramesEveryStepPathsWhenTheyChangeAHoldClearsThePlannedPath) {
  SceneBuilder b;
  msgs::vehicle::VehicleState v;
  v.pose().orientation().w(1);
  b.onVehicle(v);
  msgs::sensor::CameraView c;
  c.pose().orientation().w(1);
  c.hfov(1), c.vfov(1), c.max_range(2);
  b.onCamera(c);
  msgs::mission::MissionStatus s;
  b.onStatus(s);
  auto out = b.step(1, kAll);
  EXPECT_EQ(count(out, kTf), 2u);  // base_link and camera
  EXPECT_EQ(count(out, kCamera), 1u);
  EXPECT_EQ(count(out, kPaths), 1u);
  out = b.step(2, kAll);
  EXPECT_EQ(count(out, kTf), 2u);
  EXPECT_EQ(count(out, kPaths), 0u);
  msgs::vehicle::PathCommand hold;
  hold.mode(msgs::vehicle::PATH_HOLD);
  b.onPathCommand(hold);
  EXPECT_EQ(count(b.step(3, kAll), kPaths), 1u);
  EXPECT_EQ(count(b.step(4, kAll), kMap), 0u);  // no map yet
}

}  // namespace
}  // namespace swap::foxglove
