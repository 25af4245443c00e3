#include "ground/mission_view.hpp"
#include "swap_msgs/enum_names.hpp"

#include <algorithm>
#include <cmath>

namespace swap::ground {
namespace {

using nlohmann::json;

template <size_t N>
const char* nameOf(const char* const (&names)[N], int i) {
  return i >= 0 && i < static_cast<int>(N) ? names[i] : "?";
}

// Finite numbers only: JSON has no NaN or infinity, and the page must not get "null" surprises.
double finite(double v, double fallback = 0.0) { return std::isfinite(v) ? v : fallback; }

json waypoints(const std::vector<msgs::vehicle::Waypoint>& path) {
  json out = json::array();
  for (const auto& w : path)
    if (std::isfinite(w.x()) && std::isfinite(w.y()) && std::isfinite(w.z()))
      out.push_back({std::round(w.x() * 100) / 100, std::round(w.y() * 100) / 100, std::round(w.z() * 100) / 100});
  return out;
}

json seriesJson(const std::map<uint16_t, std::vector<std::pair<double, double>>>& all) {
  json out = json::object();
  for (const auto& [id, points] : all) {
    json p = json::array();
    for (const auto& [t, v] : points) p.push_back({std::round(t * 10) / 10, std::round(v * 10000) / 10000});
    out[std::to_string(id)] = std::move(p);
  }
  return out;
}

}  // namespace

std::string meshProblem(const msgs::semantic::SemanticMesh& mesh) {
  const size_t n = mesh.vertices().size();
  for (const auto& v : mesh.vertices())
    if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) return "a vertex is not finite";
  for (const auto& f : mesh.faces())
    if (f.v0() >= n || f.v1() >= n || f.v2() >= n) return "a face refers to a vertex the mesh does not have";
  const size_t faces = mesh.faces().size();
  if (!mesh.face_inspected().empty() && mesh.face_inspected().size() != faces)
    return "face_inspected has " + std::to_string(mesh.face_inspected().size()) + " entries for " +
           std::to_string(faces) + " faces";
  if (!mesh.face_best_distance().empty() && mesh.face_best_distance().size() != faces)
    return "face_best_distance has " + std::to_string(mesh.face_best_distance().size()) + " entries for " +
           std::to_string(faces) + " faces";
  return "";
}

MissionView::MissionView(ViewLimits limits) : limits_(limits) {}

void MissionView::bump(uint64_t Versions::*part) {
  ++(versions_.*part);
  changed_.notify_all();
}

void MissionView::addPoint(Series& series, double t, double value) {
  auto& p = series.points;
  if (!std::isfinite(t) || !std::isfinite(value)) return;
  if (!p.empty() && t <= p.back().first) {
    if (t < p.back().first - 1.0) p.clear();  // mission time went back: a new mission (or a restart)
    else return;
  }
  p.emplace_back(t, std::clamp(value, 0.0, 1.0));
  // Thin the older half instead of dropping the start: the plot keeps the whole mission.
  if (p.size() > limits_.max_series_points) {
    std::vector<std::pair<double, double>> thinned;
    for (size_t i = 0; i < p.size(); ++i)
      if (i % 2 == 0 || i + 1 == p.size()) thinned.push_back(p[i]);
    p.swap(thinned);
  }
}

void MissionView::setSource(const std::string& source, const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  source_ = source;
  source_detail_ = detail;
  bump(&Versions::state);
}

void MissionView::onStatus(const msgs::mission::MissionStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = status;
  addPoint(mesh_series_[0], status.mission_time(), status.semantic_coverage());
  for (const auto& s : status.semantics()) addPoint(mesh_series_[s.semantic_id()], status.mission_time(), s.coverage());
  bump(&Versions::state);
}

void MissionView::onVehicle(const msgs::vehicle::VehicleState& state) {
  const auto& p = state.pose().position();
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) return;
  std::lock_guard<std::mutex> lock(mutex_);
  vehicle_ = state;
  bump(&Versions::state);
}

void MissionView::onMetrics(const msgs::eval::EvalMetrics& metrics) {
  std::lock_guard<std::mutex> lock(mutex_);
  metrics_ = metrics;
  addPoint(truth_series_[0], metrics.mission_time(), metrics.coverage());
  for (const auto& s : metrics.semantics())
    if (s.total_area() > 0)
      addPoint(truth_series_[s.semantic_id()], metrics.mission_time(),
               std::min(1.0, s.seen_area() / s.total_area()));  // sums in different orders: may pass 1 by ulps
  bump(&Versions::state);
}

void MissionView::onHeartbeat(const msgs::health::Heartbeat& beat, SteadyTime now) {
  std::lock_guard<std::mutex> lock(mutex_);
  heartbeats_[beat.service()] = {beat, now};
  bump(&Versions::state);
}

std::string MissionView::onMesh(const msgs::semantic::SemanticMesh& mesh) {
  if (auto why = meshProblem(mesh); !why.empty()) return why;
  std::lock_guard<std::mutex> lock(mutex_);
  meshes_[mesh.semantic_id()] = mesh;
  bump(&Versions::meshes);
  return "";
}

void MissionView::onPlan(const msgs::planner::PlanResult& result) {
  if (result.status() != msgs::planner::PLAN_FOUND || result.path().empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  plan_ = result;
  bump(&Versions::state);
}

std::string MissionView::onMapSnapshot(const msgs::mapping::MapSnapshot& snapshot) {
  std::string why;
  if (map_.applySnapshot(snapshot, &why) == map::MapReplica::Result::kApplied) {
    std::lock_guard<std::mutex> lock(mutex_);
    bump(&Versions::map);
  }
  return why;
}

std::string MissionView::onMapUpdate(const msgs::mapping::MapUpdate& update) {
  std::string why;
  if (map_.applyUpdate(update, &why) == map::MapReplica::Result::kApplied) {
    std::lock_guard<std::mutex> lock(mutex_);
    bump(&Versions::map);
  }
  return why;
}

Versions MissionView::versions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return versions_;
}

Versions MissionView::waitForChange(const Versions& seen, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || versions_ != seen; });
  return versions_;
}

void MissionView::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  changed_.notify_all();
}

bool MissionView::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

json MissionView::state(SteadyTime now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  json out = {{"source", source_}, {"source_detail", source_detail_}, {"versions", {{"state", versions_.state},
              {"map", versions_.map}, {"meshes", versions_.meshes}}}};
  if (status_) {
    const auto& s = *status_;
    json semantics = json::array();
    for (const auto& sem : s.semantics())
      semantics.push_back({{"id", sem.semantic_id()},
                           {"phase", std::string(msgs::name(sem.phase()))},
                           {"coverage", finite(sem.coverage())},
                           {"holes", sem.holes()},
                           {"time_spent_s", finite(sem.time_spent())},
                           {"sweeps", sem.sweeps()},
                           {"tours", sem.tours()},
                           {"negative_gain_tours", sem.negative_gain_tours()},
                           {"unreachable_faces", sem.unreachable_faces()},
                           {"note", sem.note()}});
    json timeline = json::array();
    for (const auto& m : s.timeline())
      timeline.push_back({{"t", m.time_ns() * 1e-9}, {"mode", std::string(msgs::name(m.mode()))}, {"semantic", m.semantic_id()},
                          {"reason", m.reason()}});
    out["mission"] = {{"mode", std::string(msgs::name(s.mode()))},
                      {"active_semantic", s.active_semantic()},
                      {"end_reason", s.end_reason()},
                      {"mission_time_s", finite(s.mission_time())},
                      {"time_budget_s", finite(s.time_budget())},
                      {"behaviour_time_left_s", finite(s.behaviour_time_left())},
                      {"explored_volume_m3", finite(s.explored_volume())},
                      {"semantic_coverage", finite(s.semantic_coverage())},
                      {"distance_flown_m", finite(s.distance_flown())},
                      {"planner_compute_time_s", finite(s.planner_compute_time())},
                      {"detail", s.detail()},
                      {"semantics", semantics},
                      {"timeline", timeline},
                      {"last_command", {{"id", s.last_command().command_id()},
                                        {"accepted", s.last_command().accepted()},
                                        {"issuer", s.last_command().issuer()},
                                        {"reason", s.last_command().reason()}}}};
    out["flown_path"] = waypoints(s.flown_path());
  } else {
    out["mission"] = nullptr;
    out["flown_path"] = json::array();
  }
  if (metrics_) {
    json per = json::object();
    for (const auto& sem : metrics_->semantics())
      per[std::to_string(sem.semantic_id())] = {{"seen_m2", finite(sem.seen_area())}, {"total_m2", finite(sem.total_area())}};
    out["truth"] = {{"mission_time_s", finite(metrics_->mission_time())}, {"coverage", finite(metrics_->coverage())},
                    {"semantics", per}, {"collisions", metrics_->collisions()}};
  } else {
    out["truth"] = nullptr;
  }
  std::map<uint16_t, std::vector<std::pair<double, double>>> truth, mesh;
  for (const auto& [id, s] : truth_series_) truth[id] = s.points;
  for (const auto& [id, s] : mesh_series_) mesh[id] = s.points;
  out["coverage_series"] = {{"truth", seriesJson(truth)}, {"mesh", seriesJson(mesh)}};
  json services = json::array();
  for (const auto& [name, b] : heartbeats_) {
    const double age = std::chrono::duration<double>(now - b.at).count();
    services.push_back({{"service", name}, {"state", std::string(msgs::name(b.beat.state()))}, {"status", b.beat.status()},
                        {"pid", b.beat.pid()}, {"host", b.beat.host()}, {"age_s", std::round(age * 10) / 10},
                        {"alive", age <= limits_.heartbeat_timeout_s}, {"lag_samples", b.beat.lag_samples()},
                        {"sensor_lag_mean_s", finite(b.beat.sensor_lag_mean())},
                        {"sensor_lag_max_s", finite(b.beat.sensor_lag_max())}, {"security", b.beat.security()}});
  }
  out["services"] = services;
  if (vehicle_) {
    const auto& p = vehicle_->pose();
    out["robot"] = {{"position", {p.position().x(), p.position().y(), p.position().z()}},
                    {"orientation", {finite(p.orientation().w(), 1), finite(p.orientation().x()),
                                     finite(p.orientation().y()), finite(p.orientation().z())}},
                    {"yaw", finite(vehicle_->yaw())}, {"camera_pitch", finite(vehicle_->camera_pitch())},
                    {"speed_mps", finite(std::hypot(vehicle_->velocity().x(), vehicle_->velocity().y(),
                                                    vehicle_->velocity().z()))}};
  } else {
    out["robot"] = nullptr;
  }
  if (plan_)
    out["planned_path"] = {{"behaviour", std::string(msgs::name(plan_->behaviour()))}, {"semantic", plan_->semantic_id()},
                           {"request_id", plan_->request_id()}, {"points", waypoints(plan_->path())}};
  else
    out["planned_path"] = nullptr;
  json meshes = json::array();
  for (const auto& [id, m] : meshes_)
    meshes.push_back({{"id", id}, {"revision", m.revision()}, {"faces", m.faces().size()},
                      {"inspected_m2", finite(m.inspected_area())}, {"total_m2", finite(m.total_area())}});
  out["meshes"] = meshes;
  out["map"] = {{"ready", map_.ready()}, {"seq", map_.ready() ? map_.seq() : 0}};
  return out;
}

std::string MissionView::mapJson() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (map_json_version_ == versions_.map) return map_json_;
  }
  uint64_t version;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    version = versions_.map;
  }
  json out = {{"ready", map_.ready()}, {"voxels", json::array()}, {"count", 0}, {"truncated", false}};
  if (map_.ready()) {
    std::vector<int32_t> flat;
    uint64_t count = 0;
    map_.read([&](const octomap::OcTree& tree) {
      const double res = tree.getResolution();
      for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
        if (!tree.isNodeOccupied(*it)) continue;
        // A pruned leaf stands for (size / resolution)^3 finest voxels: the page draws each, up to
        // max_voxels in all; beyond, they are only counted (a leaf can be the whole tree: 2^48).
        const uint64_t n = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(it.getSize() / res)));
        count += n * n * n;
        const double x0 = it.getX() - it.getSize() / 2 + res / 2, y0 = it.getY() - it.getSize() / 2 + res / 2,
                     z0 = it.getZ() - it.getSize() / 2 + res / 2;
        for (uint64_t i = 0; i < n && flat.size() < 3 * limits_.max_voxels; ++i)
          for (uint64_t j = 0; j < n && flat.size() < 3 * limits_.max_voxels; ++j)
            for (uint64_t k = 0; k < n && flat.size() < 3 * limits_.max_voxels; ++k) {
              flat.push_back(static_cast<int32_t>(std::lround((x0 + double(i) * res) * 100)));
              flat.push_back(static_cast<int32_t>(std::lround((y0 + double(j) * res) * 100)));
              flat.push_back(static_cast<int32_t>(std::lround((z0 + double(k) * res) * 100)));
            }
      }
    });
    const auto b = map_.bounds();
    out = {{"ready", true}, {"seq", map_.seq()}, {"resolution", map_.resolution()},
           {"bounds", {{b.min.x(), b.min.y(), b.min.z()}, {b.max.x(), b.max.y(), b.max.z()}}},
           {"count", count}, {"truncated", count > limits_.max_voxels}, {"voxels_cm", std::move(flat)}};
  }
  std::lock_guard<std::mutex> lock(mutex_);
  map_json_ = toJson(out);
  map_json_version_ = version;
  return map_json_;
}

std::string MissionView::meshesJson() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (meshes_json_version_ == versions_.meshes) return meshes_json_;
  json out = json::array();
  for (const auto& [id, m] : meshes_) {
    std::vector<int32_t> vertices, faces, distance_cm;
    std::vector<uint8_t> inspected;
    for (const auto& v : m.vertices())
      for (double c : {v.x(), v.y(), v.z()}) vertices.push_back(static_cast<int32_t>(std::lround(c * 1000)));
    for (const auto& f : m.faces())
      for (uint32_t i : {f.v0(), f.v1(), f.v2()}) faces.push_back(static_cast<int32_t>(i));
    for (size_t f = 0; f < m.faces().size(); ++f) {
      inspected.push_back(f < m.face_inspected().size() && m.face_inspected()[f] ? 1 : 0);
      const float d = f < m.face_best_distance().size() ? m.face_best_distance()[f] : INFINITY;
      distance_cm.push_back(std::isfinite(d) && d >= 0 ? static_cast<int32_t>(std::lround(d * 100)) : -1);
    }
    out.push_back({{"id", id}, {"class", m.semantic_class()}, {"revision", m.revision()},
                   {"inspected_m2", finite(m.inspected_area())}, {"total_m2", finite(m.total_area())},
                   {"vertices_mm", vertices}, {"faces", faces}, {"inspected", inspected},
                   {"best_distance_cm", distance_cm}, {"holes", m.holes().size()}});
  }
  meshes_json_ = toJson(json{{"meshes", out}});
  meshes_json_version_ = versions_.meshes;
  return meshes_json_;
}

}  // namespace swap::ground
