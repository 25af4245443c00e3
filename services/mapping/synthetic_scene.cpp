#include "mapping/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace swap::mapping {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool rayBox(const octomap::point3d& o, const octomap::point3d& d, const SceneBox& b, double& t_hit) {
  double t0 = 0.0;
  double t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d(i)) < 1e-12) {
      if (o(i) < b.min(i) || o(i) > b.max(i)) return false;
      continue;
    }
    double ta = (b.min(i) - o(i)) / d(i);
    double tb = (b.max(i) - o(i)) / d(i);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (t0 <= 1e-9) return false;  // origin inside or touching: no entry hit
  t_hit = t0;
  return true;
}

bool rayCylinder(const octomap::point3d& o, const octomap::point3d& d, const SceneCylinder& c, double& t_hit) {
  double best = std::numeric_limits<double>::infinity();
  const double ox = o.x() - c.x;
  const double oy = o.y() - c.y;
  const double a = double(d.x()) * d.x() + double(d.y()) * d.y();
  if (a > 1e-12) {
    const double b = 2.0 * (ox * d.x() + oy * d.y());
    const double cc = ox * ox + oy * oy - double(c.radius) * c.radius;
    const double disc = b * b - 4 * a * cc;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const double z = o.z() + t * d.z();
      if (t > 1e-9 && z >= c.z_min && z <= c.z_max) best = t;
    }
  }
  if (std::fabs(d.z()) > 1e-12) {
    for (float zc : {c.z_min, c.z_max}) {
      const double t = (zc - o.z()) / d.z();
      if (t <= 1e-9 || t >= best) continue;
      const double x = ox + t * d.x();
      const double y = oy + t * d.y();
      if (x * x + y * y <= double(c.radius) * c.radius) best = t;
    }
  }
  if (!std::isfinite(best)) return false;
  t_hit = best;
  return true;
}

}  // namespace

void LidarModel::validate() const {
  if (channels < 1 || points_per_channel < 1) throw MappingError("lidar: channels and points_per_channel must be >= 1");
  if (!(horizontal_fov_deg > 0 && horizontal_fov_deg <= 360) || !(vertical_fov_deg > 0 && vertical_fov_deg <= 180)) {
    throw MappingError("lidar: fields of view must be in (0, 360] and (0, 180] degrees");
  }
  if (!(max_range_m > 0) || !(range_noise_m >= 0) || !(no_return_range_factor > 1.0)) {
    throw MappingError("lidar: need max_range_m > 0, range_noise_m >= 0, no_return_range_factor > 1");
  }
}

bool AnalyticScene::raycast(const octomap::point3d& origin, const octomap::point3d& dir, double max_t, double& t,
                            int32_t& semantic) const {
  double best = max_t;
  bool hit = false;
  if (dir.z() < 0) {
    const double tg = (ground_z - origin.z()) / dir.z();
    const double gx = origin.x() + tg * dir.x();
    const double gy = origin.y() + tg * dir.y();
    const bool on_ground = gx >= volume.min.x() && gx <= volume.max.x() && gy >= volume.min.y() && gy <= volume.max.y();
    if (tg > 0 && tg <= best && on_ground) {
      best = tg;
      semantic = 0;
      hit = true;
    }
  }
  double th;
  for (const SceneBox& b : boxes) {
    if (rayBox(origin, dir, b, th) && th <= best) {
      best = th;
      semantic = b.semantic;
      hit = true;
    }
  }
  for (const SceneCylinder& c : cylinders) {
    if (rayCylinder(origin, dir, c, th) && th <= best) {
      best = th;
      semantic = c.semantic;
      hit = true;
    }
  }
  t = best;
  return hit;
}

bool AnalyticScene::inside(const octomap::point3d& p) const {
  if (p.z() <= ground_z) return true;
  for (const SceneBox& b : boxes) {
    if (p.x() >= b.min.x() && p.x() <= b.max.x() && p.y() >= b.min.y() && p.y() <= b.max.y() && p.z() >= b.min.z() &&
        p.z() <= b.max.z()) {
      return true;
    }
  }
  for (const SceneCylinder& c : cylinders) {
    const double dx = p.x() - c.x;
    const double dy = p.y() - c.y;
    if (dx * dx + dy * dy <= double(c.radius) * c.radius && p.z() >= c.z_min && p.z() <= c.z_max) return true;
  }
  return false;
}

AnalyticScene AnalyticScene::plantLike(uint32_t seed) {
  AnalyticScene s;
  s.volume = Bounds{octomap::point3d(-22.0f, -14.0f, -1.0f), octomap::point3d(22.0f, 14.0f, 20.0f)};
  s.ground_z = 0.0f;
  std::mt19937 rng(seed);
  const auto uni = [&](double a, double b) { return float(std::uniform_real_distribution<double>(a, b)(rng)); };
  int32_t semantic = 1;
  // Buildings and skids.
  for (int i = 0; i < 5; ++i) {
    const float cx = uni(-18, 18), cy = uni(-10, 10), sx = uni(2, 8), sy = uni(2, 6), h = uni(3, 12);
    s.boxes.push_back({octomap::point3d(cx - sx / 2, cy - sy / 2, 0), octomap::point3d(cx + sx / 2, cy + sy / 2, h),
                       semantic <= 6 ? semantic : 0});
    ++semantic;
  }
  // Elevated pipe racks.
  for (int i = 0; i < 3; ++i) {
    const float cx = uni(-16, 16), cy = uni(-10, 10), z = uni(4, 9);
    const bool along_x = i % 2 == 0;
    const float lx = along_x ? uni(8, 16) : 0.6f, ly = along_x ? 0.6f : uni(8, 14);
    s.boxes.push_back({octomap::point3d(cx - lx / 2, cy - ly / 2, z), octomap::point3d(cx + lx / 2, cy + ly / 2, z + 0.5f),
                       0});
  }
  // Tanks and columns.
  for (int i = 0; i < 8; ++i) {
    const bool tank = i < 3;
    SceneCylinder c;
    c.x = uni(-19, 19);
    c.y = uni(-11, 11);
    c.radius = tank ? uni(1.5, 3.0) : uni(0.2, 0.5);
    c.z_min = 0;
    c.z_max = tank ? uni(6, 15) : uni(4, 10);
    c.semantic = tank && semantic <= 6 ? semantic++ : 0;
    s.cylinders.push_back(c);
  }
  return s;
}

SyntheticLidarSource::SyntheticLidarSource(AnalyticScene scene, LidarModel lidar, std::vector<octomap::point3d> poses,
                                           uint32_t seed)
    : scene_(std::move(scene)), lidar_(lidar), poses_(std::move(poses)), seed_(seed) {
  lidar_.validate();
}

std::unique_ptr<SyntheticLidarSource> SyntheticLidarSource::plantPath(size_t num_poses, uint32_t seed,
                                                                      LidarModel lidar) {
  AnalyticScene scene = AnalyticScene::plantLike(seed);
  std::vector<octomap::point3d> poses;
  // A lawnmower-like path at rising altitude, each pose lifted until it is in free space.
  for (size_t i = 0; i < num_poses; ++i) {
    const double s = num_poses > 1 ? double(i) / double(num_poses - 1) : 0.5;
    octomap::point3d p(float(-18.0 + 36.0 * s), float(9.0 * std::sin(2.0 * kPi * s)), float(2.0 + 6.0 * s));
    while (scene.inside(p) && p.z() < scene.volume.max.z() - 1.0f) p.z() += 0.5f;
    poses.push_back(p);
  }
  return std::make_unique<SyntheticLidarSource>(std::move(scene), lidar, std::move(poses), seed);
}

RawCloud SyntheticLidarSource::scan(size_t i) const {
  RawCloud cloud;
  cloud.origin = poses_.at(i);
  const size_t n = size_t(lidar_.channels) * size_t(lidar_.points_per_channel);
  cloud.points.reserve(n);
  cloud.flags.reserve(n);
  cloud.semantic_ids.reserve(n);
  std::mt19937 rng(seed_ * 7919u + uint32_t(i));
  std::normal_distribution<double> noise(0.0, lidar_.range_noise_m);
  const double hfov = lidar_.horizontal_fov_deg * kPi / 180.0;
  const double vfov = lidar_.vertical_fov_deg * kPi / 180.0;
  const bool full_circle = lidar_.horizontal_fov_deg >= 360.0;
  for (int c = 0; c < lidar_.channels; ++c) {
    const double elev = lidar_.channels > 1 ? -vfov / 2 + vfov * c / (lidar_.channels - 1) : 0.0;
    for (int k = 0; k < lidar_.points_per_channel; ++k) {
      const int denom = full_circle ? lidar_.points_per_channel : std::max(1, lidar_.points_per_channel - 1);
      const double az = -hfov / 2 + hfov * k / denom;
      const octomap::point3d dir(float(std::cos(elev) * std::cos(az)), float(std::cos(elev) * std::sin(az)),
                                 float(std::sin(elev)));
      double t;
      int32_t semantic = 0;
      if (scene_.raycast(cloud.origin, dir, lidar_.max_range_m, t, semantic)) {
        const double r = lidar_.range_noise_m > 0 ? std::max(0.05, t + noise(rng)) : t;
        cloud.points.push_back(cloud.origin + dir * float(r));
        cloud.flags.push_back(kPointHit);
        cloud.semantic_ids.push_back(semantic);
      } else {
        cloud.points.push_back(cloud.origin + dir * float(lidar_.max_range_m * lidar_.no_return_range_factor));
        cloud.flags.push_back(kPointNoReturn);
        cloud.semantic_ids.push_back(0);
      }
    }
  }
  return cloud;
}

}  // namespace swap::mapping
