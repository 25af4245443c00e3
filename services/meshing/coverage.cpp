#include "meshing/coverage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/geometry.hpp"
#include "core/params.hpp"

namespace swap::meshing {

CameraView CameraView::fromYawPitch(const Eigen::Vector3f& position, float yaw_rad, float pitch_rad, float hfov_rad,
                                    float vfov_rad, float max_range_m) {
  CameraView view;
  view.position = position;
  // Positive pitch about +y turns the x axis downward: R_y(p) * x = (cos p, 0, -sin p).
  view.orientation = Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(pitch_rad, Eigen::Vector3f::UnitY());
  view.hfov_rad = hfov_rad;
  view.vfov_rad = vfov_rad;
  view.max_range_m = max_range_m;
  return view;
}

void validate(const CameraView& view) {
  if (!view.position.allFinite()) throw std::invalid_argument("CameraView.position must be finite");
  if (!view.orientation.coeffs().allFinite() || std::abs(view.orientation.norm() - 1.0f) > 1e-3f) {
    throw std::invalid_argument("CameraView.orientation must be a finite unit quaternion");
  }
  if (!(view.hfov_rad > 0.0f && view.hfov_rad < static_cast<float>(M_PI))) {
    throw std::invalid_argument("CameraView.hfov_rad must be in (0, pi)");
  }
  if (!(view.vfov_rad > 0.0f && view.vfov_rad < static_cast<float>(M_PI))) {
    throw std::invalid_argument("CameraView.vfov_rad must be in (0, pi)");
  }
  if (!(view.max_range_m > 0.0f) || !std::isfinite(view.max_range_m)) {
    throw std::invalid_argument("CameraView.max_range_m must be finite and > 0");
  }
}

void validate(const CoverageParams& params) {
  // theta_i_max is read in degrees (theta_i_max_deg) into a float in radians: compared in that float
  // with the bounds converted the same way, so that exactly the degrees [1, 90] pass; the error reads
  // in degrees. l_max_m and the occlusion margins are not in the config: they go by their field names.
  const float theta = params.theta_i_max_rad;
  const bool theta_ok =
      theta >= static_cast<float>(core::degToRad(1)) && theta <= static_cast<float>(core::degToRad(90));
  std::ostringstream theta_problem;
  if (!theta_ok) theta_problem << "must be in [1, 90] (got " << core::radToDeg(theta) << ")";
  core::ParamCheck()
      .above("l_max_m", params.l_max_m, 0)
      .rule("theta_i_max_deg", theta_ok, theta_problem.str())
      .range("external_occluder_margin_m", params.external_occluder_margin_m, {0, core::Range{}.max})
      .range("self_occlusion_tolerance_m", params.self_occlusion_tolerance_m, {0, core::Range{}.max})
      .done();
}

CallbackOccluder::CallbackOccluder(Fn fn) : fn_(std::move(fn)) {
  if (!fn_) throw std::invalid_argument("CallbackOccluder needs a callable");
}

// ---------------------------------------------------------------------------------------------
// Bounding volume hierarchy over triangles (median split on centroids, up to 4 faces per leaf).

struct MeshOccluder::Bvh {
  struct Node {
    Eigen::AlignedBox3f box;
    std::uint32_t first = 0;  // leaf: range in order; inner: index of left child (right = left + 1)
    std::uint32_t count = 0;  // > 0 for leaves
  };
  std::vector<Eigen::Vector3f> a, e1, e2;  // per face: vertex 0 and the two edge vectors
  std::vector<std::uint32_t> order;        // face ids, grouped by leaf
  std::vector<Node> nodes;

  explicit Bvh(const Mesh& mesh) {
    const std::size_t n = mesh.faces.size();
    a.resize(n);
    e1.resize(n);
    e2.resize(n);
    std::vector<Eigen::Vector3f> centroids(n);
    for (std::size_t f = 0; f < n; ++f) {
      const Face& face = mesh.faces[f];
      a[f] = mesh.vertices[face[0]];
      e1[f] = mesh.vertices[face[1]] - a[f];
      e2[f] = mesh.vertices[face[2]] - a[f];
      centroids[f] = mesh.faceCentroid(f);
    }
    order.resize(n);
    std::iota(order.begin(), order.end(), 0u);
    if (n == 0) return;
    nodes.reserve(2 * n / 2 + 2);
    nodes.emplace_back();
    build(0, 0, static_cast<std::uint32_t>(n), centroids);
  }

  void build(std::size_t node, std::uint32_t first, std::uint32_t count, const std::vector<Eigen::Vector3f>& centroids) {
    Eigen::AlignedBox3f box;
    Eigen::AlignedBox3f centre_box;
    for (std::uint32_t i = first; i < first + count; ++i) {
      const std::uint32_t f = order[i];
      box.extend(a[f]);
      box.extend(a[f] + e1[f]);
      box.extend(a[f] + e2[f]);
      centre_box.extend(centroids[f]);
    }
    nodes[node].box = box;
    if (count <= 4) {
      nodes[node].first = first;
      nodes[node].count = count;
      return;
    }
    int axis = 0;
    centre_box.sizes().maxCoeff(&axis);
    const std::uint32_t half = count / 2;
    std::nth_element(order.begin() + first, order.begin() + first + half, order.begin() + first + count,
                     [&](std::uint32_t l, std::uint32_t r) { return centroids[l][axis] < centroids[r][axis]; });
    const auto left = static_cast<std::uint32_t>(nodes.size());
    nodes.emplace_back();
    nodes.emplace_back();
    nodes[node].first = left;
    nodes[node].count = 0;
    build(left, first, half, centroids);
    build(left + 1, first + half, count - half, centroids);
  }

  // Segment o + t d, t in [0, 1]; true when a face other than `ignored` is hit with t < t_max.
  bool hits(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max, std::int64_t ignored) const {
    if (nodes.empty()) return false;
    const Eigen::Vector3f inv = d.cwiseInverse();  // inf components are handled by the slab test
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes[stack[--top]];
      if (!segmentHitsBox(node.box, o, inv, t_max)) continue;
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
          const std::uint32_t f = order[i];
          if (static_cast<std::int64_t>(f) == ignored) continue;
          if (segmentHitsTriangle(f, o, d, t_max)) return true;
        }
      } else if (top + 2 <= 64) {
        stack[top++] = node.first;
        stack[top++] = node.first + 1;
      }
    }
    return false;
  }

  static bool segmentHitsBox(const Eigen::AlignedBox3f& box, const Eigen::Vector3f& o, const Eigen::Vector3f& inv,
                             float t_max) {
    float t0 = 0.0f;
    float t1 = t_max;
    for (int k = 0; k < 3; ++k) {
      float near = (box.min()[k] - o[k]) * inv[k];
      float far = (box.max()[k] - o[k]) * inv[k];
      if (std::isnan(near) || std::isnan(far)) {  // 0 * inf: origin on the slab plane, parallel ray
        if (o[k] < box.min()[k] || o[k] > box.max()[k]) return false;
        continue;
      }
      if (near > far) std::swap(near, far);
      t0 = std::max(t0, near);
      t1 = std::min(t1, far);
      if (t0 > t1) return false;
    }
    return true;
  }

  // Moeller-Trumbore, two-sided.
  bool segmentHitsTriangle(std::uint32_t f, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_max) const {
    const Eigen::Vector3f p = d.cross(e2[f]);
    const float det = e1[f].dot(p);
    if (std::abs(det) < 1e-12f) return false;
    const float inv_det = 1.0f / det;
    const Eigen::Vector3f s = o - a[f];
    const float u = s.dot(p) * inv_det;
    if (u < 0.0f || u > 1.0f) return false;
    const Eigen::Vector3f q = s.cross(e1[f]);
    const float v = d.dot(q) * inv_det;
    if (v < 0.0f || u + v > 1.0f) return false;
    const float t = e2[f].dot(q) * inv_det;
    return t > 1e-6f && t < t_max;
  }
};

MeshOccluder::MeshOccluder(const Mesh& mesh) : bvh_(std::make_unique<Bvh>(mesh)) {}
MeshOccluder::~MeshOccluder() = default;
MeshOccluder::MeshOccluder(MeshOccluder&&) noexcept = default;
MeshOccluder& MeshOccluder::operator=(MeshOccluder&&) noexcept = default;

std::size_t MeshOccluder::faceCount() const { return bvh_->a.size(); }

bool MeshOccluder::blocked(const Eigen::Vector3f& from, const Eigen::Vector3f& to) const {
  return blockedIgnoring(from, to, -1, 1e-4f * (to - from).norm());
}

bool MeshOccluder::blockedIgnoring(const Eigen::Vector3f& from, const Eigen::Vector3f& to, std::int64_t ignored_face,
                                   float end_tolerance_m) const {
  const Eigen::Vector3f d = to - from;
  const float length = d.norm();
  if (!(length > 0.0f)) return false;
  const float t_max = 1.0f - end_tolerance_m / length;
  if (t_max <= 0.0f) return false;
  return bvh_->hits(from, d, t_max, ignored_face);
}

// ---------------------------------------------------------------------------------------------

void FaceCoverage::reset(std::size_t n) {
  inspected.assign(n, 0);
  best_distance_m.assign(n, std::numeric_limits<float>::infinity());
}

std::size_t FaceCoverage::inspectedCount() const {
  return static_cast<std::size_t>(std::count(inspected.begin(), inspected.end(), std::uint8_t{1}));
}

double FaceCoverage::inspectedAreaFraction(const Mesh& mesh) const {
  double total = 0.0;
  double seen = 0.0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const double area = mesh.faceArea(f);
    total += area;
    if (f < inspected.size() && inspected[f] != 0) seen += area;
  }
  return total > 0.0 ? seen / total : 0.0;
}

const char* toString(FaceVisibility visibility) {
  switch (visibility) {
    case FaceVisibility::kInspected: return "inspected";
    case FaceVisibility::kBehindCamera: return "behind_camera";
    case FaceVisibility::kOutsideFrustum: return "outside_frustum";
    case FaceVisibility::kTooFar: return "too_far";
    case FaceVisibility::kGrazingAngle: return "grazing_angle";
    case FaceVisibility::kBackFacing: return "back_facing";
    case FaceVisibility::kOccluded: return "occluded";
  }
  return "unknown";
}

namespace {

// The geometric checks; on success returns kInspected and the distance.
FaceVisibility evaluateGeometry(const Mesh& mesh, std::size_t face, const CameraView& view,
                                const Eigen::Matrix3f& world_to_camera, float cos_theta_max, float range,
                                Eigen::Vector3f& centroid, float& distance) {
  centroid = mesh.faceCentroid(face);
  const Eigen::Vector3f offset = centroid - view.position;
  const Eigen::Vector3f local = world_to_camera * offset;
  if (!(local.x() > 0.0f)) return FaceVisibility::kBehindCamera;
  if (std::abs(std::atan2(local.y(), local.x())) > 0.5f * view.hfov_rad ||
      std::abs(std::atan2(local.z(), local.x())) > 0.5f * view.vfov_rad) {
    return FaceVisibility::kOutsideFrustum;
  }
  distance = offset.norm();
  if (distance > range) return FaceVisibility::kTooFar;
  const float cos_angle = -mesh.face_normals[face].dot(offset) / distance;
  if (!(cos_angle > 0.0f)) return FaceVisibility::kBackFacing;
  if (!(cos_angle > cos_theta_max)) return FaceVisibility::kGrazingAngle;
  return FaceVisibility::kInspected;
}

bool occluded(const CameraView& view, const CoverageParams& params, std::size_t face, const Eigen::Vector3f& centroid,
              float distance, const MeshOccluder* self_occluder, const Occluder* external) {
  if (self_occluder != nullptr &&
      self_occluder->blockedIgnoring(view.position, centroid, static_cast<std::int64_t>(face),
                                     params.self_occlusion_tolerance_m)) {
    return true;
  }
  if (external != nullptr && distance > params.external_occluder_margin_m) {
    const Eigen::Vector3f end = centroid + (view.position - centroid) * (params.external_occluder_margin_m / distance);
    if (external->blocked(view.position, end)) return true;
  }
  return false;
}

}  // namespace

FaceVisibility evaluateFace(const Mesh& mesh, std::size_t face, const CameraView& view, const CoverageParams& params,
                            const MeshOccluder* self_occluder, const Occluder* external) {
  validate(view);
  validate(params);
  if (face >= mesh.faces.size() || mesh.face_normals.size() != mesh.faces.size()) {
    throw std::invalid_argument("evaluateFace: face index out of range or normals missing");
  }
  const Eigen::Matrix3f world_to_camera = view.orientation.toRotationMatrix().transpose();
  Eigen::Vector3f centroid;
  float distance = 0.0f;
  const FaceVisibility geometry = evaluateGeometry(mesh, face, view, world_to_camera,
                                                   std::cos(params.theta_i_max_rad),
                                                   std::min(params.l_max_m, view.max_range_m), centroid, distance);
  if (geometry != FaceVisibility::kInspected) return geometry;
  return occluded(view, params, face, centroid, distance, self_occluder, external) ? FaceVisibility::kOccluded
                                                                                   : FaceVisibility::kInspected;
}

ViewMarkResult markView(const Mesh& mesh, const CameraView& view, const CoverageParams& params,
                        const MeshOccluder* self_occluder, const Occluder* external, FaceCoverage& coverage) {
  validate(view);
  validate(params);
  if (mesh.face_normals.size() != mesh.faces.size()) throw std::invalid_argument("markView: normals missing");
  if (coverage.size() != mesh.faces.size()) coverage.reset(mesh.faces.size());
  const Eigen::Matrix3f world_to_camera = view.orientation.toRotationMatrix().transpose();
  const float cos_theta_max = std::cos(params.theta_i_max_rad);
  const float range = std::min(params.l_max_m, view.max_range_m);
  ViewMarkResult result;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    Eigen::Vector3f centroid;
    float distance = 0.0f;
    if (evaluateGeometry(mesh, f, view, world_to_camera, cos_theta_max, range, centroid, distance) !=
        FaceVisibility::kInspected) {
      continue;
    }
    if (occluded(view, params, f, centroid, distance, self_occluder, external)) {
      ++result.occluded;
      continue;
    }
    ++result.inspected_in_view;
    if (coverage.inspected[f] == 0) {
      coverage.inspected[f] = 1;
      ++result.newly_inspected;
    } else if (distance < coverage.best_distance_m[f]) {
      ++result.improved_distance;
    }
    coverage.best_distance_m[f] = std::min(coverage.best_distance_m[f], distance);
  }
  return result;
}

namespace {

// The closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3f closestOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                  const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate face
  return a + ab * (vb / denom) + ac * (vc / denom);
}

// Old faces by the grid cells (of size `cell`) their bounding boxes, grown by `cell`, overlap:
// the faces within `cell` of a point are all in the point's own cell.
class FaceGrid {
 public:
  FaceGrid(const Mesh& mesh, float cell) : inv_(1.0f / cell) {
    for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
      Eigen::AlignedBox3f box;
      for (const auto v : mesh.faces[f]) box.extend(mesh.vertices[v]);
      const Eigen::Vector3f lo = (box.min().array() - cell) * inv_, hi = (box.max().array() + cell) * inv_;
      for (auto x = cellOf(lo.x()); x <= cellOf(hi.x()); ++x)
        for (auto y = cellOf(lo.y()); y <= cellOf(hi.y()); ++y)
          for (auto z = cellOf(lo.z()); z <= cellOf(hi.z()); ++z) cells_[key(x, y, z)].push_back(f);
    }
  }
  const std::vector<std::uint32_t>* near(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f c = p * inv_;
    const auto it = cells_.find(key(cellOf(c.x()), cellOf(c.y()), cellOf(c.z())));
    return it == cells_.end() ? nullptr : &it->second;
  }

 private:
  static std::int64_t cellOf(float v) { return static_cast<std::int64_t>(std::floor(v)); }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x & 0x1fffff) << 42) | (static_cast<std::uint64_t>(y & 0x1fffff) << 21) |
           static_cast<std::uint64_t>(z & 0x1fffff);
  }
  float inv_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// Sample points spread over a face: its centroid and one point towards each vertex.
std::array<Eigen::Vector3f, 4> facePoints(const Mesh& mesh, std::size_t f) {
  const Eigen::Vector3f c = mesh.faceCentroid(f);
  std::array<Eigen::Vector3f, 4> out{c, c, c, c};
  for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(k) + 1] = c + 0.6f * (mesh.vertices[mesh.faces[f][k]] - c);
  return out;
}

}  // namespace

FaceCoverage transferCoverage(const Mesh& old_mesh, const FaceCoverage& old_coverage, const Mesh& new_mesh,
                              float tolerance_m, float min_normal_dot) {
  if (!(tolerance_m > 0.0f) || !std::isfinite(tolerance_m)) {
    throw std::invalid_argument("transferCoverage: tolerance_m must be finite and > 0");
  }
  FaceCoverage result;
  result.reset(new_mesh.faces.size());
  if (old_coverage.size() != old_mesh.faces.size() || old_coverage.inspectedCount() == 0) return result;
  // By geometry, not by centroids: each sample point of a new face takes the state of the old
  // surface under it (the nearest old face within tolerance and of a similar normal, inspected or
  // not, so the inspected region does not dilate), and the face is inspected when most of its
  // area is. A coarse face over many fine old ones, or the reverse, keeps its inspected share.
  const FaceGrid grid(old_mesh, tolerance_m);
  const float tolerance_squared = tolerance_m * tolerance_m;
  const bool check_normals = old_mesh.face_normals.size() == old_mesh.faces.size() &&
                             new_mesh.face_normals.size() == new_mesh.faces.size();
  for (std::size_t f = 0; f < new_mesh.faces.size(); ++f) {
    int covered = 0;  // weights: the centroid 2, each point towards a vertex 1 (no ties of 5)
    float distance = std::numeric_limits<float>::infinity();
    const auto points = facePoints(new_mesh, f);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      const auto* candidates = grid.near(p);
      if (!candidates) continue;
      float best = tolerance_squared;
      std::int64_t match = -1;
      for (const std::uint32_t old : *candidates) {
        if (check_normals && old_mesh.face_normals[old].dot(new_mesh.face_normals[f]) < min_normal_dot) continue;
        const auto& t = old_mesh.faces[old];
        const float d2 =
            (closestOnTriangle(p, old_mesh.vertices[t[0]], old_mesh.vertices[t[1]], old_mesh.vertices[t[2]]) - p)
                .squaredNorm();
        if (d2 <= best) best = d2, match = old;
      }
      if (match < 0 || old_coverage.inspected[static_cast<std::size_t>(match)] == 0) continue;
      covered += i == 0 ? 2 : 1;
      distance = std::min(distance, old_coverage.best_distance_m[static_cast<std::size_t>(match)]);
    }
    if (covered >= 3) {
      result.inspected[f] = 1;
      result.best_distance_m[f] = distance;
    }
  }
  return result;
}

}  // namespace swap::meshing
