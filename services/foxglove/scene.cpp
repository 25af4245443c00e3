#include "foxglove/scene.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace swap::foxglove {
namespace {

::foxglove::Color color(double r, double g, double b, double a = 1.0) {
  ::foxglove::Color c;
  c.r(r), c.g(g), c.b(b), c.a(a);
  return c;
}

::foxglove::Pose identity() {
  ::foxglove::Pose p;
  p.orientation().w(1.0);
  return p;
}

::foxglove::Point3 point(double x, double y, double z) {
  ::foxglove::Point3 p;
  p.x(x), p.y(y), p.z(z);
  return p;
}

::foxglove::SceneEntity entity(const std::string& id, const char* frame, uint64_t stamp_ns) {
  ::foxglove::SceneEntity e;
  e.timestamp(timeOf(stamp_ns));
  e.frame_id(frame);
  e.id(id);
  return e;
}

::foxglove::LinePrimitive line(::foxglove::LineType type, double thickness, const ::foxglove::Color& c) {
  ::foxglove::LinePrimitive l;
  l.type(type);
  l.pose(identity());
  l.thickness(thickness);
  l.scale_invariant(false);
  l.color(c);
  return l;
}

::foxglove::FrameTransform transform(const char* child, const msgs::common::Pose& pose, uint64_t stamp_ns) {
  ::foxglove::FrameTransform t;
  t.timestamp(timeOf(stamp_ns));
  t.parent_frame_id(kWorldFrame);
  t.child_frame_id(child);
  t.translation().x(pose.position().x()), t.translation().y(pose.position().y()), t.translation().z(pose.position().z());
  const auto& q = pose.orientation();
  t.rotation().x(q.x()), t.rotation().y(q.y()), t.rotation().z(q.z()), t.rotation().w(q.w());
  return t;
}

}  // namespace

::foxglove::Time timeOf(uint64_t stamp_ns) {
  ::foxglove::Time t;
  t.sec(static_cast<uint32_t>(stamp_ns / 1'000'000'000ull));
  t.nsec(static_cast<uint32_t>(stamp_ns % 1'000'000'000ull));
  return t;
}

::foxglove::SceneEntity meshEntity(const msgs::semantic::SemanticMesh& mesh, uint64_t stamp_ns) {
  auto e = entity("semantic/" + std::to_string(mesh.semantic_id()), kWorldFrame, stamp_ns);
  ::foxglove::KeyValuePair coverage;
  coverage.key("inspected_share");
  coverage.value(std::to_string(mesh.total_area() > 0 ? mesh.inspected_area() / mesh.total_area() : 0.0));
  e.metadata().push_back(coverage);
  ::foxglove::TriangleListPrimitive tri;
  tri.pose(identity());
  tri.color(color(0.6, 0.6, 0.6));
  const auto inspected = color(0.15, 0.75, 0.3), pending = color(0.55, 0.55, 0.58);
  const auto& v = mesh.vertices();
  const auto& faces = mesh.faces();
  tri.points().reserve(3 * faces.size());
  tri.colors().reserve(3 * faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& f = faces[i];
    if (f.v0() >= v.size() || f.v1() >= v.size() || f.v2() >= v.size()) continue;  // checked on receipt too
    const bool done = i < mesh.face_inspected().size() && mesh.face_inspected()[i];
    for (const auto k : {f.v0(), f.v1(), f.v2()}) {
      tri.points().push_back(point(v[k].x(), v[k].y(), v[k].z()));
      tri.colors().push_back(done ? inspected : pending);
    }
  }
  e.triangles().push_back(std::move(tri));
  return e;
}

::foxglove::SceneUpdate pathsUpdate(const msgs::mission::MissionStatus& status,
                                    const std::vector<msgs::vehicle::Waypoint>& planned, uint64_t stamp_ns) {
  ::foxglove::SceneUpdate u;
  auto flown = entity("path/flown", kWorldFrame, stamp_ns);
  auto l = line(::foxglove::LINE_STRIP, 0.08, color(0.2, 0.45, 0.95));
  for (const auto& w : status.flown_path()) l.points().push_back(point(w.x(), w.y(), w.z()));
  flown.lines().push_back(std::move(l));
  u.entities().push_back(std::move(flown));
  auto next = entity("path/planned", kWorldFrame, stamp_ns);
  auto p = line(::foxglove::LINE_STRIP, 0.06, color(1.0, 0.6, 0.1));
  for (const auto& w : planned) p.points().push_back(point(w.x(), w.y(), w.z()));
  next.lines().push_back(std::move(p));
  u.entities().push_back(std::move(next));
  return u;
}

::foxglove::FrameTransform bodyFrame(const msgs::vehicle::VehicleState& state, uint64_t stamp_ns) {
  return transform(kBodyFrame, state.pose(), stamp_ns);
}

::foxglove::FrameTransform cameraFrame(const msgs::sensor::CameraView& view, uint64_t stamp_ns) {
  return transform(kCameraFrame, view.pose(), stamp_ns);
}

::foxglove::SceneEntity frustumEntity(const msgs::sensor::CameraView& view, uint64_t stamp_ns) {
  auto e = entity("camera/frustum", kCameraFrame, stamp_ns);
  e.frame_locked(true);
  auto l = line(::foxglove::LINE_LIST, 0.03, color(1.0, 0.9, 0.2));
  const double r = std::isfinite(view.max_range()) ? view.max_range() : 2.0;
  const double y = r * std::tan(view.hfov() / 2), z = r * std::tan(view.vfov() / 2);
  const ::foxglove::Point3 apex = point(0, 0, 0);
  const ::foxglove::Point3 corners[4] = {point(r, y, z), point(r, -y, z), point(r, -y, -z), point(r, y, -z)};
  for (int i = 0; i < 4; ++i) {
    l.points().push_back(apex), l.points().push_back(corners[i]);
    l.points().push_back(corners[i]), l.points().push_back(corners[(i + 1) % 4]);
  }
  e.lines().push_back(std::move(l));
  return e;
}

::foxglove::PointCloud occupiedCloud(const octomap::OcTree& tree, std::size_t max_points, uint64_t stamp_ns) {
  ::foxglove::PointCloud c;
  c.timestamp(timeOf(stamp_ns));
  c.frame_id(kWorldFrame);
  c.pose(identity());
  c.point_stride(12);
  const char* names[] = {"x", "y", "z"};
  for (uint32_t i = 0; i < 3; ++i) {
    ::foxglove::PackedElementField f;
    f.name(names[i]);
    f.offset(4 * i);
    f.type(::foxglove::FLOAT32);
    c.fields().push_back(f);
  }
  auto& data = c.data();
  const double res = tree.getResolution();
  const auto add = [&](double x, double y, double z) {
    const float xyz[3] = {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
    const auto* b = reinterpret_cast<const uint8_t*>(xyz);
    data.insert(data.end(), b, b + sizeof xyz);
  };
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end && data.size() < 12 * max_points; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    // A pruned leaf: its finest voxels (bounded by max_points in all: a leaf can be the whole tree).
    const auto n = static_cast<uint64_t>(std::max(1.0, std::round(it.getSize() / res)));
    const double x0 = it.getX() - it.getSize() / 2 + res / 2, y0 = it.getY() - it.getSize() / 2 + res / 2,
                 z0 = it.getZ() - it.getSize() / 2 + res / 2;
    for (uint64_t i = 0; i < n && data.size() < 12 * max_points; ++i)
      for (uint64_t j = 0; j < n && data.size() < 12 * max_points; ++j)
        for (uint64_t k = 0; k < n && data.size() < 12 * max_points; ++k)
          add(x0 + double(i) * res, y0 + double(j) * res, z0 + double(k) * res);
  }
  return c;
}

}  // namespace swap::foxglove
