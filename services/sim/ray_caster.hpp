// Embree 3 ray casting over the world's triangle soup; thread-parallel batches via TBB.
#pragma once

#include "sim/types.hpp"

#include <functional>
#include <limits>
#include <memory>
#include <vector>

namespace swap::sim {

/// One ray: origin, unit direction, range limit in metres.
struct Ray {
  Eigen::Vector3f origin;
  Eigen::Vector3f direction;
  float max_range = std::numeric_limits<float>::infinity();
};

/// Result of one ray; triangle and semantic are meaningful only when `hit`.
struct RayHit {
  bool hit = false;
  float distance = 0.0f;        ///< metres along the ray
  uint32_t triangle = 0;        ///< index into the soup
  int32_t semantic_id = 0;      ///< 0 = not a semantic
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< unit outward normal of the hit triangle
};

/// Ray caster over a fixed triangle soup. Thread-safe for concurrent queries after construction.
class RayCaster {
 public:
  /// Builds the acceleration structure; `threads` caps batch parallelism (0 = all cores).
  explicit RayCaster(const TriangleSoup& soup, int threads = 0);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Closest hit along one ray.
  RayHit cast(const Ray& ray) const;
  /// True if anything lies on the ray within (0, max_range).
  bool occluded(const Ray& ray) const;
  /// Casts all rays, in parallel over at most `threads` threads (0 = the constructor's setting).
  void castBatch(const std::vector<Ray>& rays, std::vector<RayHit>& hits, int threads = 0) const;
  /// Calls `visit(triangle)` for every triangle whose bounds may overlap the sphere (a broad phase:
  /// candidates, not exact hits). Stops early if `visit` returns false.
  void forEachTriangleNear(const Eigen::Vector3d& centre, double radius,
                           const std::function<bool(uint32_t)>& visit) const;

  const TriangleSoup& soup() const { return soup_; }
  /// Threads batch casting uses by default.
  int threads() const { return threads_; }

 private:
  void castRange(const Ray* rays, RayHit* hits, size_t count) const;

  TriangleSoup soup_;
  std::vector<Eigen::Vector3f> normals_;
  int threads_;
  struct Embree;
  std::unique_ptr<Embree> embree_;
};

}  // namespace swap::sim
