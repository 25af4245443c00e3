#include "sim/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swap::sim {
namespace {

uint32_t addVertex(IndexedMesh& m, const Eigen::Vector3d& v) {
  m.vertices.push_back(v);
  return static_cast<uint32_t>(m.vertices.size() - 1);
}

// Quad a-b-c-d given counter-clockwise from outside, as two triangles.
void addQuad(IndexedMesh& m, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  m.triangles.push_back({a, b, c});
  m.triangles.push_back({a, c, d});
}

// Unit vector perpendicular to t.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& t) {
  const Eigen::Vector3d helper = std::abs(t.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  return t.cross(helper).normalized();
}

}  // namespace

int segmentCount(double angle_rad, double radius, const TessellationParams& tess) {
  const double step = std::max(tess.angle_step_deg, 0.5) * M_PI / 180.0;
  // In double until clamped, so huge radii cannot overflow the int.
  const double by_angle = std::ceil(angle_rad / step - 1e-9);
  const double by_edge = tess.min_edge_m > 0.0 ? std::ceil(angle_rad * radius / tess.min_edge_m) : by_angle;
  const double min_for_arc = std::max(2.0, std::ceil(tess.min_segments * angle_rad / (2.0 * M_PI) - 1e-9));
  const double n = std::clamp(std::min(by_angle, by_edge), min_for_arc, 4096.0);
  return std::isfinite(n) ? static_cast<int>(n) : 4096;
}

IndexedMesh makeBox(const Eigen::Vector3d& size) {
  IndexedMesh m;
  const Eigen::Vector3d h = size / 2.0;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  // Corner index bits: x=1, y=2, z=4. Each face listed counter-clockwise seen from outside.
  addQuad(m, 0, 2, 3, 1);  // -z
  addQuad(m, 4, 5, 7, 6);  // +z
  addQuad(m, 0, 1, 5, 4);  // -y
  addQuad(m, 2, 6, 7, 3);  // +y
  addQuad(m, 0, 4, 6, 2);  // -x
  addQuad(m, 1, 3, 7, 5);  // +x
  return m;
}

IndexedMesh makeCylinder(double radius, double height, CapMode caps, const TessellationParams& tess) {
  IndexedMesh m;
  const int n = segmentCount(2.0 * M_PI, radius, tess);
  const double hz = height / 2.0;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    addVertex(m, {radius * std::cos(a), radius * std::sin(a), -hz});
    addVertex(m, {radius * std::cos(a), radius * std::sin(a), hz});
  }
  for (int i = 0; i < n; ++i) {
    const auto j = static_cast<uint32_t>((i + 1) % n);
    const auto b0 = static_cast<uint32_t>(2 * i), t0 = b0 + 1, b1 = 2 * j, t1 = b1 + 1;
    addQuad(m, b0, b1, t1, t0);
  }
  if (caps == CapMode::kBoth || caps == CapMode::kTop) {
    const uint32_t c = addVertex(m, {0, 0, hz});
    for (int i = 0; i < n; ++i)
      m.triangles.push_back({c, static_cast<uint32_t>(2 * i + 1), static_cast<uint32_t>(2 * ((i + 1) % n) + 1)});
  }
  if (caps == CapMode::kBoth || caps == CapMode::kBottom) {
    const uint32_t c = addVertex(m, {0, 0, -hz});
    for (int i = 0; i < n; ++i)
      m.triangles.push_back({c, static_cast<uint32_t>(2 * ((i + 1) % n)), static_cast<uint32_t>(2 * i)});
  }
  return m;
}

IndexedMesh makeSphere(double radius, const TessellationParams& tess) {
  IndexedMesh m;
  const int n_lon = segmentCount(2.0 * M_PI, radius, tess);
  const int n_lat = std::max(2, segmentCount(M_PI, radius, tess));
  const uint32_t south = addVertex(m, {0, 0, -radius});
  for (int j = 1; j < n_lat; ++j) {
    const double lat = -M_PI / 2.0 + M_PI * j / n_lat;
    for (int i = 0; i < n_lon; ++i) {
      const double lon = 2.0 * M_PI * i / n_lon;
      addVertex(m, {radius * std::cos(lat) * std::cos(lon), radius * std::cos(lat) * std::sin(lon), radius * std::sin(lat)});
    }
  }
  const uint32_t north = addVertex(m, {0, 0, radius});
  auto ring = [&](int j, int i) { return static_cast<uint32_t>(1 + (j - 1) * n_lon + (i % n_lon)); };
  for (int i = 0; i < n_lon; ++i) {
    m.triangles.push_back({south, ring(1, i + 1), ring(1, i)});
    m.triangles.push_back({north, ring(n_lat - 1, i), ring(n_lat - 1, i + 1)});
    for (int j = 1; j + 1 < n_lat; ++j) addQuad(m, ring(j, i), ring(j, i + 1), ring(j + 1, i + 1), ring(j + 1, i));
  }
  return m;
}

IndexedMesh makePipe(double radius, const std::vector<Eigen::Vector3d>& points, CapMode caps,
                     const TessellationParams& tess) {
  if (points.size() < 2) throw std::invalid_argument("needs at least 2 points");
  std::vector<Eigen::Vector3d> tangents;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector3d d = points[i + 1] - points[i];
    if (d.norm() < 1e-6) throw std::invalid_argument("points " + std::to_string(i) + " and " + std::to_string(i + 1) + " coincide");
    tangents.push_back(d.normalized());
  }
  for (size_t i = 1; i < tangents.size(); ++i)
    if (tangents[i - 1].dot(tangents[i]) < -0.5)
      throw std::invalid_argument("turns by more than 120 deg at point " + std::to_string(i));

  const int n = segmentCount(2.0 * M_PI, radius, tess);
  IndexedMesh m;
  // Frame (e1, e2) perpendicular to the current tangent, carried along by minimal rotations.
  Eigen::Vector3d e1 = anyPerpendicular(tangents[0]);
  auto addRing = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& t, const Eigen::Vector3d* miter) {
    const Eigen::Vector3d e2 = t.cross(e1);
    const auto first = static_cast<uint32_t>(m.vertices.size());
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / n;
      Eigen::Vector3d offset = radius * (std::cos(a) * e1 + std::sin(a) * e2);
      // Slide the ring point along the incoming tangent onto the joint's bisecting plane.
      if (miter) offset -= t * (offset.dot(*miter) / t.dot(*miter));
      m.vertices.push_back(centre + offset);
    }
    return first;
  };
  std::vector<uint32_t> rings;
  rings.push_back(addRing(points[0], tangents[0], nullptr));
  for (size_t j = 1; j + 1 < points.size(); ++j) {
    const Eigen::Vector3d miter = (tangents[j - 1] + tangents[j]).normalized();
    rings.push_back(addRing(points[j], tangents[j - 1], &miter));
    e1 = Eigen::Quaterniond::FromTwoVectors(tangents[j - 1], tangents[j]) * e1;
    e1 = (e1 - e1.dot(tangents[j]) * tangents[j]).normalized();
  }
  rings.push_back(addRing(points.back(), tangents.back(), nullptr));
  for (size_t r = 0; r + 1 < rings.size(); ++r)
    for (int k = 0; k < n; ++k) {
      const uint32_t a0 = rings[r] + k, a1 = rings[r] + (k + 1) % n;
      const uint32_t b0 = rings[r + 1] + k, b1 = rings[r + 1] + (k + 1) % n;
      addQuad(m, a0, a1, b1, b0);
    }
  if (caps == CapMode::kBoth || caps == CapMode::kBottom) {
    const uint32_t c = addVertex(m, points.front());
    for (int k = 0; k < n; ++k) m.triangles.push_back({c, rings.front() + (k + 1) % n, rings.front() + k});
  }
  if (caps == CapMode::kBoth || caps == CapMode::kTop) {
    const uint32_t c = addVertex(m, points.back());
    for (int k = 0; k < n; ++k) m.triangles.push_back({c, rings.back() + k, rings.back() + (k + 1) % n});
  }
  return m;
}

IndexedMesh makeTorus(double major_radius, double minor_radius, double sweep_rad, CapMode caps,
                      const TessellationParams& tess) {
  IndexedMesh m;
  const bool full = sweep_rad >= 2.0 * M_PI - 1e-9;
  const int nu = segmentCount(std::min(sweep_rad, 2.0 * M_PI), major_radius + minor_radius, tess);
  const int nv = segmentCount(2.0 * M_PI, minor_radius, tess);
  const int rings = full ? nu : nu + 1;
  for (int i = 0; i < rings; ++i) {
    const double u = sweep_rad * i / nu;
    const Eigen::Vector3d er(std::cos(u), std::sin(u), 0.0);
    for (int j = 0; j < nv; ++j) {
      const double v = 2.0 * M_PI * j / nv;
      addVertex(m, (major_radius + minor_radius * std::cos(v)) * er + Eigen::Vector3d(0, 0, minor_radius * std::sin(v)));
    }
  }
  auto idx = [&](int i, int j) { return static_cast<uint32_t>((i % rings) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) addQuad(m, idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
  if (!full) {
    if (caps == CapMode::kBoth || caps == CapMode::kBottom) {
      const uint32_t c = addVertex(m, {major_radius, 0.0, 0.0});
      for (int j = 0; j < nv; ++j) m.triangles.push_back({c, idx(0, j), idx(0, j + 1)});
    }
    if (caps == CapMode::kBoth || caps == CapMode::kTop) {
      const uint32_t c = addVertex(m, major_radius * Eigen::Vector3d(std::cos(sweep_rad), std::sin(sweep_rad), 0.0));
      for (int j = 0; j < nv; ++j) m.triangles.push_back({c, idx(nu, j + 1), idx(nu, j)});
    }
  }
  return m;
}

}  // namespace swap::sim
