#include "sim/ray_caster.hpp"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

namespace swap::sim {

struct RayCaster::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::unique_ptr<tbb::task_arena> arena;
};

namespace {

void embreeError(void* /*user*/, RTCError code, const char* str) {
  // Errors during construction are rethrown below via rtcGetDeviceError; this keeps a message.
  (void)code;
  (void)str;
}

void fillRay(const Ray& r, RTCRayHit& rh) {
  rh.ray.org_x = r.origin.x();
  rh.ray.org_y = r.origin.y();
  rh.ray.org_z = r.origin.z();
  rh.ray.dir_x = r.direction.x();
  rh.ray.dir_y = r.direction.y();
  rh.ray.dir_z = r.direction.z();
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = r.max_range;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.time = 0.0f;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

bool validRay(const Ray& r) {
  return r.origin.allFinite() && r.direction.allFinite() && r.direction.squaredNorm() > 0.0f && r.max_range > 0.0f;
}

struct NearQuery {
  const std::function<bool(uint32_t)>* visit;
  bool stopped = false;
};

bool nearCallback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<NearQuery*>(args->userPtr);
  if (q->stopped) return false;
  if (!(*q->visit)(args->primID)) q->stopped = true;
  return false;  // the query radius is unchanged
}

}  // namespace

RayCaster::RayCaster(const TriangleSoup& soup, int threads)
    : soup_(soup), threads_(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
      embree_(std::make_unique<Embree>()) {
  if (soup_.triangles.empty()) throw std::invalid_argument("RayCaster: the triangle soup is empty");
  if (soup_.triangle_semantic.size() != soup_.triangles.size())
    throw std::invalid_argument("RayCaster: triangle_semantic size does not match the triangles");
  for (const auto& v : soup_.vertices)
    if (!v.allFinite()) throw std::invalid_argument("RayCaster: a vertex is not finite");
  for (const auto& t : soup_.triangles)
    for (uint32_t i : t)
      if (i >= soup_.vertices.size()) throw std::invalid_argument("RayCaster: triangle index out of range");

  normals_.reserve(soup_.size());
  for (size_t t = 0; t < soup_.size(); ++t) normals_.push_back(soup_.normal(t).cast<float>());

  embree_->device = rtcNewDevice(nullptr);
  if (!embree_->device) throw std::runtime_error("RayCaster: rtcNewDevice failed");
  rtcSetDeviceErrorFunction(embree_->device, embreeError, nullptr);
  embree_->scene = rtcNewScene(embree_->device);
  rtcSetSceneBuildQuality(embree_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), soup_.vertices.size()));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), soup_.triangles.size()));
  if (!vb || !ib) throw std::runtime_error("RayCaster: Embree buffer allocation failed");
  for (size_t i = 0; i < soup_.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(soup_.vertices[i][k]);
  for (size_t i = 0; i < soup_.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = soup_.triangles[i][k];
  rtcCommitGeometry(geom);
  rtcAttachGeometry(embree_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(embree_->scene);
  const RTCError err = rtcGetDeviceError(embree_->device);
  if (err != RTC_ERROR_NONE) throw std::runtime_error("RayCaster: Embree error " + std::to_string(err));
  embree_->arena = std::make_unique<tbb::task_arena>(threads_);
}

RayCaster::~RayCaster() {
  if (embree_) {
    if (embree_->scene) rtcReleaseScene(embree_->scene);
    if (embree_->device) rtcReleaseDevice(embree_->device);
  }
}

RayHit RayCaster::cast(const Ray& ray) const {
  RayHit out;
  if (!validRay(ray)) return out;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fillRay(ray, rh);
  rtcIntersect1(embree_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.distance = rh.ray.tfar;
  out.triangle = rh.hit.primID;
  out.semantic_id = soup_.triangle_semantic[rh.hit.primID];
  out.normal = normals_[rh.hit.primID];
  return out;
}

void RayCaster::castRange(const Ray* rays, RayHit* hits, size_t count) const {
  // Packets of 16: neighbouring lidar rays are coherent, and Embree traces a packet with SIMD.
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[16];
  for (size_t first = 0; first < count; first += 16) {
    const size_t n = std::min<size_t>(16, count - first);
    for (size_t j = 0; j < 16; ++j) {
      const bool ok = j < n && validRay(rays[first + j]);
      valid[j] = ok ? -1 : 0;
      const Ray& r = rays[first + (j < n ? j : 0)];
      packet.ray.org_x[j] = r.origin.x();
      packet.ray.org_y[j] = r.origin.y();
      packet.ray.org_z[j] = r.origin.z();
      packet.ray.dir_x[j] = ok ? r.direction.x() : 1.0f;
      packet.ray.dir_y[j] = ok ? r.direction.y() : 0.0f;
      packet.ray.dir_z[j] = ok ? r.direction.z() : 0.0f;
      packet.ray.tnear[j] = 0.0f;
      packet.ray.tfar[j] = ok ? r.max_range : 0.0f;
      packet.ray.mask[j] = 0xFFFFFFFFu;
      packet.ray.time[j] = 0.0f;
      packet.ray.flags[j] = 0;
      packet.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.primID[j] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, embree_->scene, &ctx, &packet);
    for (size_t j = 0; j < n; ++j) {
      RayHit& out = hits[first + j];
      out = RayHit{};
      if (!valid[j] || packet.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
      const uint32_t prim = packet.hit.primID[j];
      out.hit = true;
      out.distance = packet.ray.tfar[j];
      out.triangle = prim;
      out.semantic_id = soup_.triangle_semantic[prim];
      out.normal = normals_[prim];
    }
  }
}

bool RayCaster::occluded(const Ray& ray) const {
  if (!validRay(ray)) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fillRay(ray, rh);
  rtcOccluded1(embree_->scene, &ctx, &rh.ray);
  return rh.ray.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

void RayCaster::castBatch(const std::vector<Ray>& rays, std::vector<RayHit>& hits, int threads) const {
  hits.resize(rays.size());
  if (rays.empty()) return;
  const int n = threads > 0 ? std::min(threads, threads_) : threads_;
  constexpr size_t kGrain = 1024;  // big enough to amortise scheduling, small enough to balance
  if (n <= 1 || rays.size() <= kGrain) {
    castRange(rays.data(), hits.data(), rays.size());
    return;
  }
  auto work = [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), kGrain), [&](const tbb::blocked_range<size_t>& r) {
      castRange(rays.data() + r.begin(), hits.data() + r.begin(), r.size());
    });
  };
  if (n == threads_) {
    embree_->arena->execute(work);
  } else {
    tbb::task_arena arena(n);
    arena.execute(work);
  }
}

void RayCaster::forEachTriangleNear(const Eigen::Vector3d& centre, double radius,
                                    const std::function<bool(uint32_t)>& visit) const {
  if (!centre.allFinite() || !(radius >= 0.0)) return;
  RTCPointQuery q;
  q.x = static_cast<float>(centre.x());
  q.y = static_cast<float>(centre.y());
  q.z = static_cast<float>(centre.z());
  q.radius = static_cast<float>(radius);
  q.time = 0.0f;
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  NearQuery user{&visit};
  rtcPointQuery(embree_->scene, &q, &ctx, nearCallback, &user);
}

}  // namespace swap::sim
