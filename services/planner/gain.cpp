#include "planner/gain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "core/params.hpp"

namespace swap::planner {

void GainParams::validate() const {
  // The angles are kept in radians but read in degrees (gain.*_deg): checked in degrees, so that an
  // error reads in the unit of the key it names.
  core::ParamCheck()
      // The range sensor's field of view is its file's (sensor.yaml), checked there.
      .rule("depth_sensor",
            depth_sensor.hfov > 0 && depth_sensor.hfov <= 2 * M_PI + 1e-9 && depth_sensor.vfov > 0 &&
                depth_sensor.vfov <= M_PI &&
                std::abs(depth_sensor.elevation) + depth_sensor.vfov / 2 <= M_PI / 2 + 1e-9,
            "the range sensor's field of view is out of range")
      .range("depth_range", depth_sensor.range, {0.1, 200})
      .range("camera_hfov_deg", core::radToDeg(camera.hfov), {1, 360})
      .range("camera_vfov_deg", core::radToDeg(camera.vfov), {1, 180})
      .range("camera_range", camera.range, {0.1, 200})
      .range("ray_step_deg", core::radToDeg(ray_step), {0.1, 20})
      .done();
}

CountedCells::CountedCells(const OccupancyGrid& grid, double range, size_t max_local_cells) {
  reach_ = rayReach(range, grid.resolution());
  width_ = size_t(2 * reach_ + 1);
  local_ = width_ * width_ * width_ <= max_local_cells;
  if (local_) bits_.assign((width_ * width_ * width_ + 63) / 64, 0);
  else stamps_.assign(size_t(grid.sizeX()) * grid.sizeY() * grid.sizeZ(), 0);
}

void CountedCells::reset(const Index& centre) {
  if (local_) {
    std::fill(bits_.begin(), bits_.end(), 0);
    lo_ = {centre.x - reach_, centre.y - reach_, centre.z - reach_};
    return;
  }
  if (++stamp_ == 0) {  // wrapped: forget the old stamps
    std::fill(stamps_.begin(), stamps_.end(), 0);
    stamp_ = 1;
  }
}

GainEvaluator::GainEvaluator(const OccupancyGrid& grid, const GainParams& params, unsigned threads)
    : grid_(grid), params_(params), threads_(std::max(1u, threads)) {
  params.validate();
  depth_rays_ = rayDirections(params.depth_sensor);
  camera_rays_ = rayDirections(params.camera);
  const double range = std::max(params.depth_sensor.range, params.camera.range);
  counted_.assign(threads_, CountedCells(grid, range));
}

std::vector<core::Vec3> GainEvaluator::rayDirections(const Frustum& f) const {
  std::vector<core::Vec3> rays;
  const double step = params_.ray_step;
  const int n_el = std::max(1, static_cast<int>(std::round(f.vfov / step)));
  for (int e = 0; e <= n_el; ++e) {
    const double el = f.elevation - 0.5 * f.vfov + f.vfov * e / n_el;
    // Fewer azimuth samples towards the poles keeps the spacing on the sphere even.
    const double ring = f.hfov * std::max(0.05, std::cos(el));
    const int n_az = std::max(1, static_cast<int>(std::round(ring / step)));
    const bool full = f.allAround();
    for (int a = 0; a < n_az + (full ? 0 : 1); ++a) {
      const double az = full ? 2 * M_PI * a / n_az : -0.5 * f.hfov + f.hfov * a / std::max(1, n_az);
      rays.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
  return rays;
}

RayTree::RayTree(const std::vector<core::Vec3>& directions, double range, double resolution) {
  reach_ = rayReach(range, resolution);
  if (reach_ > std::numeric_limits<int16_t>::max()) throw std::invalid_argument("gain range / resolution too large");
  // The rays' cells come from traverseRay itself, in a cube of free cells around the origin's.
  struct Cube {
    int n;
    double r;
    double resolution() const { return r; }
    int sizeX() const { return n; }
    int sizeY() const { return n; }
    int sizeZ() const { return n; }
    Cell atLinear(size_t) const { return Cell::kFree; }
  } const cube{2 * reach_ + 1, resolution};
  RayOrigin origin;
  origin.index = {reach_, reach_, reach_};
  origin.cell_lo = core::Vec3::Constant(reach_ * resolution);
  origin.point = origin.cell_lo + originInCell() * resolution;
  origin.inside = true;

  // A trie of the rays' cell sequences, then flattened depth first.
  struct Trie {
    int16_t dx, dy, dz;
    std::vector<uint32_t> children;
  };
  std::vector<Trie> trie{{0, 0, 0, {}}};
  for (const auto& d : directions) {
    uint32_t at = 0;
    traverseRay(cube, origin, d, range, [&](const Index& i, size_t, Cell) {
      const auto dx = int16_t(i.x - reach_), dy = int16_t(i.y - reach_), dz = int16_t(i.z - reach_);
      if (dx == 0 && dy == 0 && dz == 0) return true;  // the root: every ray starts there
      const auto& children = trie[at].children;
      const auto next = std::find_if(children.begin(), children.end(), [&](uint32_t c) {
        return trie[c].dx == dx && trie[c].dy == dy && trie[c].dz == dz;
      });
      if (next != children.end()) {
        at = *next;
        return true;
      }
      trie.push_back({dx, dy, dz, {}});
      trie[at].children.push_back(uint32_t(trie.size() - 1));
      at = uint32_t(trie.size() - 1);
      return true;
    });
  }
  // Depth first, iteratively: a node's end is known once its last child's subtree is out.
  struct Open {
    uint32_t trie, node;
    size_t child;
  };
  nodes_.reserve(trie.size());
  nodes_.push_back({0, 0, 0, 0});
  std::vector<Open> open{{0, 0, 0}};
  while (!open.empty()) {
    Open& top = open.back();
    if (top.child < trie[top.trie].children.size()) {
      const uint32_t c = trie[top.trie].children[top.child++];
      nodes_.push_back({trie[c].dx, trie[c].dy, trie[c].dz, 0});
      open.push_back({c, uint32_t(nodes_.size() - 1), 0});
      continue;
    }
    nodes_[top.node].end = uint32_t(nodes_.size());
    open.pop_back();
  }
}

namespace {

/// Walks a ray tree from cell `o`: `visit(index, linear, cell)` returns false to stop that node's
/// rays. With kClip, nodes outside the grid stop theirs (a ray that left the box stays out).
template <bool kClip, class Visit>
void walkTree(const RayTree& tree, const OccupancyGrid& grid, const Index& o, Visit&& visit) {
  const auto& nodes = tree.nodes();
  const long sy = grid.sizeX(), sz = long(grid.sizeX()) * grid.sizeY();
  const long base = long(grid.linear(o));
  for (size_t n = 0; n < nodes.size();) {
    const RayTree::Node& node = nodes[n];
    const Index i{o.x + node.dx, o.y + node.dy, o.z + node.dz};
    if (kClip && !grid.inside(i)) {
      n = node.end;
      continue;
    }
    const size_t l = size_t(base + node.dx + sy * node.dy + sz * node.dz);
    n = visit(i, l, grid.atLinear(l)) ? n + 1 : node.end;
  }
}

}  // namespace

template <class Cast>
double GainEvaluator::count(GainKind kind, CountedCells& counted, Cast&& cast) const {
  double gain = 0;
  if (kind == GainKind::kVolumetric) {
    cast([&](const Index& i, size_t l, Cell c) {
      if (c == Cell::kOccupied) return false;
      if (c == Cell::kUnknown && counted.firstVisit(i, l)) gain += 1;
      return true;
    });
    return gain;
  }
  const int nx = grid_.sizeX(), ny = grid_.sizeY(), nz = grid_.sizeZ();
  const size_t sy = size_t(nx), sz = size_t(nx) * size_t(ny);
  auto nextToFree = [&](const Index& i, size_t l) {  // outside the grid is unknown, never free
    return (i.x + 1 < nx && grid_.atLinear(l + 1) == Cell::kFree) || (i.x > 0 && grid_.atLinear(l - 1) == Cell::kFree) ||
           (i.y + 1 < ny && grid_.atLinear(l + sy) == Cell::kFree) || (i.y > 0 && grid_.atLinear(l - sy) == Cell::kFree) ||
           (i.z + 1 < nz && grid_.atLinear(l + sz) == Cell::kFree) || (i.z > 0 && grid_.atLinear(l - sz) == Cell::kFree);
  };
  cast([&](const Index& i, size_t l, Cell c) {
    const bool surface_candidate = c == Cell::kUnknown || (c == Cell::kOccupied && !grid_.seenByCameraLinear(l));
    if (surface_candidate && nextToFree(i, l) && counted.firstVisit(i, l)) gain += 1;
    return c != Cell::kOccupied;
  });
  return gain;
}

double GainEvaluator::gainByRays(const core::Vec3& p, double yaw, GainKind kind, CountedCells& counted) const {
  const RayOrigin start = rayOrigin(grid_, p);
  if (!start.inside) return 0;  // no ray is cast from outside the grid
  counted.reset(start.index);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(yaw, core::Vec3::UnitZ()).toRotationMatrix();
  return count(kind, counted, [&](auto&& visit) {
    for (const auto& ray : rays(kind)) traverseRay(grid_, start, rot * ray, frustum(kind).range, visit);
  });
}

double GainEvaluator::gainByTree(const core::Vec3& p, const RayTree& tree, GainKind kind, CountedCells& counted) const {
  const Index o = grid_.indexOf(p);
  if (!grid_.inside(o)) return 0;
  counted.reset(o);
  const int r = tree.reach();
  const bool clip =
      o.x < r || o.y < r || o.z < r || o.x + r >= grid_.sizeX() || o.y + r >= grid_.sizeY() || o.z + r >= grid_.sizeZ();
  return count(kind, counted, [&](auto&& visit) {
    if (clip)
      walkTree<true>(tree, grid_, o, visit);
    else
      walkTree<false>(tree, grid_, o, visit);
  });
}

int GainEvaluator::yawBins(GainKind kind) const {
  if (frustum(kind).allAround()) return 1;
  return std::max(1, static_cast<int>(std::lround(2 * M_PI / params_.ray_step)));
}

int GainEvaluator::yawBin(GainKind kind, double yaw) const {
  const int n = yawBins(kind);
  if (n == 1 || !std::isfinite(yaw)) return 0;
  const long k = std::lround(yaw / (2 * M_PI) * n) % n;
  return int(k < 0 ? k + n : k);
}

const RayTree& GainEvaluator::tree(GainKind kind, int bin) {
  auto& trees = trees_[kind == GainKind::kVolumetric ? 0 : 1];
  if (trees.empty()) trees.resize(size_t(yawBins(kind)));
  auto& t = trees[size_t(bin)];
  if (!t) {
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(binYaw(kind, bin), core::Vec3::UnitZ()).toRotationMatrix();
    std::vector<core::Vec3> directions;
    for (const auto& ray : rays(kind)) directions.push_back(rot * ray);
    t = std::make_unique<const RayTree>(directions, frustum(kind).range, grid_.resolution());
  }
  return *t;
}

std::vector<double> GainEvaluator::evaluate(const std::vector<core::Vec3>& positions, const std::vector<double>& yaws,
                                            GainKind kind, GainMethod method) {
  if (yaws.size() != positions.size()) throw std::invalid_argument("gain: one yaw per position");
  std::vector<const RayTree*> trees(positions.size(), nullptr);
  if (method == GainMethod::kRayTree) {  // built here, before the threads share them
    for (size_t k = 0; k < positions.size(); ++k) trees[k] = &tree(kind, yawBin(kind, yaws[k]));
  }
  std::vector<double> gains(positions.size(), 0);
  auto work = [&](unsigned t) {
    for (size_t k = t; k < positions.size(); k += threads_) {
      gains[k] = trees[k] ? gainByTree(positions[k], *trees[k], kind, counted_[t])
                          : gainByRays(positions[k], yaws[k], kind, counted_[t]);
    }
  };
  if (threads_ == 1 || positions.size() < 4) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads_; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  return gains;
}

double GainEvaluator::evaluateOne(const core::Vec3& position, double yaw, GainKind kind, GainMethod method) {
  return evaluate({position}, {yaw}, kind, method).front();
}

void GainEvaluator::markCameraView(OccupancyGrid& grid, const core::Pose& camera, const Frustum& frustum,
                                   double ray_step) {
  GainParams p;
  p.camera = frustum;
  p.ray_step = ray_step;
  // Directions in the camera frame (x forward), rotated by the full camera orientation.
  const int n_el = std::max(1, static_cast<int>(std::round(frustum.vfov / ray_step)));
  const int n_az = std::max(1, static_cast<int>(std::round(frustum.hfov / ray_step)));
  const Eigen::Matrix3d rot = camera.orientation.toRotationMatrix();
  for (int e = 0; e <= n_el; ++e) {
    const double el = -0.5 * frustum.vfov + frustum.vfov * e / n_el;
    for (int a = 0; a <= n_az; ++a) {
      const double az = -0.5 * frustum.hfov + frustum.hfov * a / n_az;
      const core::Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      castRay(grid, camera.position, rot * d, frustum.range, [&](const Index& i, Cell c) {
        if (c != Cell::kOccupied) return true;
        grid.markSeenByCamera(i);
        return false;
      });
    }
  }
}

}  // namespace swap::planner
