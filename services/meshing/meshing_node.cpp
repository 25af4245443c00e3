#include "meshing/meshing_node.hpp"

#include <spdlog/spdlog.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "core/params.hpp"
#include "sensor/range_sensor.hpp"

namespace swap::meshing {

namespace {

/// A float parameter whose range is its struct's validate(): beyond float it saturates, which is
/// out of every such range.
float toFloat(double v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return static_cast<float>(std::clamp(v, -kMax, kMax));
}

Eigen::Vector3f vec3f(const msgs::common::Vec3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

msgs::common::Vec3 vecMsg(const Eigen::Vector3f& v) {
  msgs::common::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

}  // namespace

MeshingNodeParams MeshingNodeParams::fromConfig(const core::Config& c) {
  MeshingNodeParams p;
  auto& m = p.mesher.meshing;
  // The mesher's ranges are validate(MesherParams)'s, declared once there and checked below.
  m.leaf_m = toFloat(c.getDouble("leaf"));
  m.max_edge_length_factor = toFloat(c.getDouble("max_edge_length_factor"));
  m.min_points = c.getCount("min_points");
  m.smoothing_neighbours = static_cast<int>(c.getInt("smoothing_neighbours", {0, 200}));
  m.holes.min_perimeter_m = c.getDouble("holes.min_perimeter");
  m.holes.min_edges = c.getCount("holes.min_edges");
  p.r_min_px_per_cm2 = c.getDouble("coverage.r_min_px_per_cm2", {1e-4, 1e6});
  p.mesher.coverage.l_max_m = 1e4f;  // the limit is set per view from r_min and the view's intrinsics
  p.mesher.coverage.theta_i_max_rad = toFloat(core::degToRad(c.getDouble("coverage.theta_i_max_deg")));
  // The range sensor's range bounds a plausible point's distance from its sensor.
  const auto sensor = sensor::loadRangeSensor(c);
  p.mesher.max_point_range_m = toFloat(sensor.max_range_m);
  p.sensor = sensor.describe();
  p.mesher.max_semantic_extent_m = toFloat(c.getDouble("max_semantic_extent"));
  p.mesher.max_points_per_semantic = c.getCount("max_points_per_semantic");
  p.remesh_period_s = c.getDouble("remesh_period_s", {0.05, 3600});
  p.checkpoint_period_s = c.getDouble("checkpoint_period_s", {1, 86400});
  p.marks_period_s = c.getDouble("marks_period_s", {0.1, 86400});
  p.state_dir = c.getString("state_dir", "");
  p.occlusion_by_map = c.getBool("occlusion_by_map");
  core::validateConfig(c, [&] { validate(p.mesher); });
  return p;
}

MeshingNode::MeshingNode(dds::Service& service, const core::Config& config)
    : service_(service),
      params_(MeshingNodeParams::fromConfig(config)),
      mesher_(params_.mesher) {
  spdlog::info("range sensor {}: semantic points farther from it are dropped", params_.sensor);
  if (!params_.state_dir.empty()) {
    journal_ = std::make_unique<CloudJournal>(params_.state_dir);
    const size_t restored = journal_->replay(
        [this](uint32_t id, const OrientedCloud& cloud) { mesher_.addOrientedPoints(id, cloud); });
    if (restored) spdlog::info("restored {} semantic points from {}", restored, params_.state_dir);
    restoreMarks();
  }
  auto& dp = service.participant();
  meshes_ = std::make_unique<dds::Writer<msgs::semantic::SemanticMeshPubSubType>>(dp, dds::topics::kSemanticMesh);
  snapshots_ = std::make_unique<dds::Reader<msgs::mapping::MapSnapshotPubSubType>>(
      dp, dds::topics::kMapSnapshot,
      [this](const msgs::mapping::MapSnapshot& s, const dds::fdds::SampleInfo& info) {
        std::string why;
        if (replica_.applySnapshot(s, &why) == map::MapReplica::Result::kRejected) service_.participant().reject(dds::topics::kMapSnapshot.name, service_.participant().senderIdentity(info), why);
      });
  updates_ = std::make_unique<dds::Reader<msgs::mapping::MapUpdatePubSubType>>(
      dp, dds::topics::kMapUpdate,
      [this](const msgs::mapping::MapUpdate& u, const dds::fdds::SampleInfo& info) {
        std::string why;
        if (replica_.applyUpdate(u, &why) == map::MapReplica::Result::kRejected) service_.participant().reject(dds::topics::kMapUpdate.name, service_.participant().senderIdentity(info), why);
      });
  clouds_ = std::make_unique<dds::Reader<msgs::sensor::SegmentedCloudPubSubType>>(
      dp, dds::topics::kSemanticPoints, [this](const msgs::sensor::SegmentedCloud& c, const dds::fdds::SampleInfo&) { onCloud(c); });
  cameras_ = std::make_unique<dds::Reader<msgs::sensor::CameraViewPubSubType>>(
      dp, dds::topics::kCamera, [this](const msgs::sensor::CameraView& v, const dds::fdds::SampleInfo&) { onCamera(v); });
  worker_ = std::thread([this] { work(); });
}

MeshingNode::~MeshingNode() {
  clouds_.reset();
  spdlog::info("received {} semantic points in {} samples", received_points_.load(), received_samples_.load());
  cameras_.reset();
  stopping_ = true;
  wake_.notify_all();
  worker_.join();
  updates_.reset();
  snapshots_.reset();
  checkpoint();
  if (journal_) saveMarks();
}

void MeshingNode::onCloud(const msgs::sensor::SegmentedCloud& cloud) {
  const size_t n = cloud.xyz().size() / 3;
  received_points_ += n;
  ++received_samples_;
  if (cloud.header().frame_id() != "world" || cloud.xyz().size() % 3 || cloud.semantic().size() != n ||
      cloud.flags().size() != n) {
    rejected_.record("cloud with a wrong frame or mismatched sizes");
    return;
  }
  const Eigen::Vector3f origin = vec3f(cloud.sensor_pose().position());
  if (!origin.allFinite()) {
    rejected_.record("cloud with a non-finite sensor origin");
    return;
  }
  std::map<uint32_t, std::vector<Eigen::Vector3f>> by_semantic;
  for (size_t i = 0; i < n; ++i) {
    const uint16_t id = cloud.semantic()[i];
    if (id == 0 || (cloud.flags()[i] & msgs::sensor::POINT_NO_RETURN)) continue;
    by_semantic[id].emplace_back(cloud.xyz()[3 * i], cloud.xyz()[3 * i + 1], cloud.xyz()[3 * i + 2]);
  }
  std::lock_guard<std::mutex> lock(journal_mutex_);
  for (auto& [id, points] : by_semantic) {
    const auto added = mesher_.addPoints(id, points, origin);
    const size_t rejected = added.rejected_non_finite + added.rejected_out_of_bounds + added.rejected_out_of_range;
    if (rejected) rejected_.record("semantic points (non-finite, out of bounds or range)", rejected);
    if (journal_ && added.accepted) {
      // Journal exactly what the mesher kept, with its view directions.
      OrientedCloud batch;
      for (const auto& p : points) {
        if (!p.allFinite()) continue;
        const Eigen::Vector3f d = origin - p;
        if (d.norm() < 1e-6f) continue;
        batch.points.push_back(p);
        batch.view_dirs.push_back(d.normalized());
      }
      try {
        journal_->append(id, batch);
      } catch (const std::exception& e) {
        persist_error_ = e.what();
        unjournaled_.record(e.what(), batch.points.size());
      }
    }
  }
  service_.recordSensorLag(cloud.header().stamp_ns());
}

void MeshingNode::onCamera(const msgs::sensor::CameraView& view) {
  CameraView v;
  v.position = vec3f(view.pose().position());
  const auto& q = view.pose().orientation();
  v.orientation = Eigen::Quaternionf(static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                                     static_cast<float>(q.z()));
  v.hfov_rad = static_cast<float>(view.hfov());
  v.vfov_rad = static_cast<float>(view.vfov());
  // l_max: the distance at which a fronto-parallel surface still gets r_min pixels per cm^2.
  const double px_per_m2_at_1m = double(view.width_px()) * double(view.height_px()) /
                                 (4.0 * std::tan(view.hfov() / 2) * std::tan(view.vfov() / 2));
  const double l_max = std::sqrt(px_per_m2_at_1m / (1e4 * params_.r_min_px_per_cm2));
  v.max_range_m = static_cast<float>(std::min(view.max_range(), l_max));
  if (!v.position.allFinite() || !v.orientation.coeffs().allFinite() || v.orientation.norm() < 1e-6f ||
      !(v.hfov_rad > 0) || !(v.vfov_rad > 0) || v.hfov_rad >= M_PI || v.vfov_rad >= M_PI || !(v.max_range_m > 0)) {
    rejected_.record("invalid camera view");
    return;
  }
  v.orientation.normalize();
  // Occupied voxels between the camera and a face block the view (the face's own voxels are
  // excluded by the mesher's margin).
  CallbackOccluder by_map([this](const Eigen::Vector3f& from, const Eigen::Vector3f& to) {
    bool blocked = false;
    if (!replica_.ready()) return false;
    replica_.read([&](const octomap::OcTree& tree) {
      octomap::KeyRay ray;
      if (!tree.computeRayKeys(octomap::point3d(from.x(), from.y(), from.z()), octomap::point3d(to.x(), to.y(), to.z()),
                               ray))
        return;
      for (const auto& key : ray) {
        const auto* node = tree.search(key);
        if (node && tree.isNodeOccupied(node)) {
          blocked = true;
          return;
        }
      }
    });
    return blocked;
  });
  try {
    const auto results = mesher_.markCameraViewAll(v, params_.occlusion_by_map ? &by_map : nullptr);
    for (const auto& [id, r] : results)
      if (r.newly_inspected || r.improved_distance) publish(id);
  } catch (const std::invalid_argument& e) {
    rejected_.record(std::string("camera view: ") + e.what());
  }
}

void MeshingNode::publish(uint32_t semantic_id) {
  const auto snap = mesher_.snapshot(semantic_id);
  if (!snap || snap->mesh.empty()) return;
  std::lock_guard<std::mutex> lock(publish_mutex_);
  msgs::semantic::SemanticMesh msg;
  msg.header().stamp_ns(service_.clock().valid() ? service_.clock().now() : 0);
  msg.header().frame_id("world");
  const auto revision = ++revisions_[semantic_id];
  msg.header().seq(revision);
  msg.semantic_id(static_cast<uint16_t>(semantic_id));
  msg.revision(revision);
  msg.point_count(static_cast<uint32_t>(snap->cloud.stored_points));
  const auto& mesh = snap->mesh;
  for (const auto& p : mesh.vertices) msg.vertices().push_back([&] {
      msgs::common::Vec3 v;
      v.x(p.x());
      v.y(p.y());
      v.z(p.z());
      return v;
    }());
  double inspected_area = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    msgs::semantic::Face face;
    face.v0(mesh.faces[f][0]);
    face.v1(mesh.faces[f][1]);
    face.v2(mesh.faces[f][2]);
    msg.faces().push_back(face);
    const bool inspected = f < snap->coverage.size() && snap->coverage.inspected[f];
    msg.face_inspected().push_back(inspected);
    msg.face_best_distance().push_back(f < snap->coverage.size() ? snap->coverage.best_distance_m[f] : INFINITY);
    if (inspected) inspected_area += mesh.faceArea(f);
  }
  for (const auto& e : snap->boundary.boundary_edges) {
    msgs::semantic::Edge edge;
    edge.v0(e.v0);
    edge.v1(e.v1);
    edge.face(e.face);
    msg.boundary_edges().push_back(edge);
  }
  for (const auto& h : snap->boundary.holes) {
    msgs::semantic::Hole hole;
    hole.edge_count(static_cast<uint32_t>(h.edgeCount()));
    hole.perimeter(h.perimeter_m);
    hole.centroid(vecMsg(h.centroid));
    hole.edges(h.edges);
    msg.holes().push_back(hole);
  }
  // Oriented bounding box: principal axes of the vertices.
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (const auto& p : mesh.vertices) mean += p;
  mean /= static_cast<float>(mesh.vertices.size());
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const auto& p : mesh.vertices) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(cov);
  Eigen::Matrix3f axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(0) = -axes.col(0);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (const auto& p : mesh.vertices) {
    const Eigen::Vector3f local = axes.transpose() * (p - mean);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  const Eigen::Vector3f centre = mean + axes * (0.5f * (lo + hi));
  const Eigen::Quaternionf q(axes);
  msg.bounding_box().pose().position(vecMsg(centre));
  msg.bounding_box().pose().orientation().w(q.w());
  msg.bounding_box().pose().orientation().x(q.x());
  msg.bounding_box().pose().orientation().y(q.y());
  msg.bounding_box().pose().orientation().z(q.z());
  msg.bounding_box().half_extent(vecMsg(0.5f * (hi - lo)));
  msg.inspected_area(inspected_area);
  msg.total_area(mesh.surfaceArea());
  meshes_->write(msg);
}

void MeshingNode::work() {
  while (!stopping_) {
    for (const auto id : mesher_.dirtySemantics()) {
      if (stopping_) return;
      // One remesh takes milliseconds to seconds (the paper: 24 ms for a typical semantic); two
      // minutes means the reconstruction hangs, and the service stops beating (Service::pledge).
      const auto pledge = service_.pledge("remesh of semantic " + std::to_string(id), std::chrono::minutes(2));
      const auto report = mesher_.remesh(id);
      if (report.mesh_replaced) {
        publish(id);
        spdlog::debug("semantic {}: {} faces, {} holes in {:.1f} ms", id, report.faces, report.holes,
                      report.timings.total_ms);
      } else if (!report.diagnostic.empty()) {
        spdlog::debug("semantic {}: no mesh: {}", id, report.diagnostic);
      }
    }
    std::unique_lock<std::mutex> lock(wake_mutex_);
    wake_.wait_for(lock, std::chrono::duration<double>(params_.remesh_period_s), [this] { return stopping_.load(); });
  }
}

void MeshingNode::checkpoint() {
  if (!journal_) return;
  std::lock_guard<std::mutex> lock(journal_mutex_);
  std::map<uint32_t, OrientedCloud> clouds;
  for (const auto id : mesher_.semanticIds()) clouds[id] = mesher_.cloud(id);
  try {
    journal_->checkpoint(clouds);
    persist_error_.clear();
  } catch (const std::exception& e) {
    // The previous checkpoint and the journal are intact; keep serving and say so.
    persist_error_ = e.what();
    spdlog::error("cloud checkpoint failed: {}", e.what());
  }
  last_checkpoint_ = std::chrono::steady_clock::now();
}

namespace {
std::filesystem::path marksDir(const std::string& state_dir) { return std::filesystem::path(state_dir) / "marks"; }
}  // namespace

void MeshingNode::saveMarks() {
  // Camera marks live on the meshes, which the clouds rebuild: save each mesh with its coverage,
  // and a restarted service carries the marks onto its first new mesh.
  try {
    const auto dir = marksDir(params_.state_dir);
    std::filesystem::create_directories(dir);
    for (const auto id : mesher_.semanticIds()) {
      const auto snap = mesher_.snapshot(id);
      if (!snap || snap->mesh.empty() || snap->coverage.inspectedCount() == 0) continue;
      const auto path = dir / ("semantic_" + std::to_string(id) + ".ply");
      writeMeshPly(path.string() + ".tmp", snap->mesh, &snap->coverage, 7.0f);
      std::filesystem::rename(path.string() + ".tmp", path);
    }
    if (!marks_error_.empty()) spdlog::info("camera marks saved again");
    marks_error_.clear();
  } catch (const std::exception& e) {
    if (marks_error_.empty()) spdlog::error("camera marks not saved: {}", e.what());
    marks_error_ = e.what();
  }
  last_marks_ = std::chrono::steady_clock::now();
}

void MeshingNode::restoreMarks() {
  std::error_code ec;
  size_t semantics = 0, inspected = 0;
  for (const auto& entry : std::filesystem::directory_iterator(marksDir(params_.state_dir), ec)) {
    const auto name = entry.path().filename().string();
    unsigned id = 0;
    char tail = 0;
    if (std::sscanf(name.c_str(), "semantic_%u.pl%c", &id, &tail) != 2 || tail != 'y' || id == 0 || id > 65535) continue;
    try {
      PlyMesh saved = readMeshPly(entry.path().string());
      const size_t faces = saved.coverage.inspectedCount();
      mesher_.restoreMarks(id, std::move(saved.mesh), std::move(saved.coverage));
      ++semantics;
      inspected += faces;
    } catch (const std::exception& e) {
      spdlog::error("camera marks {} not restored: {}", entry.path().string(), e.what());
    }
  }
  if (semantics) spdlog::info("restored the camera marks of {} semantics ({} faces inspected)", semantics, inspected);
}

void MeshingNode::step() {
  if (journal_ && std::chrono::steady_clock::now() - last_checkpoint_ >
                      std::chrono::duration<double>(params_.checkpoint_period_s))
    checkpoint();
  if (journal_ && std::chrono::steady_clock::now() - last_marks_ > std::chrono::duration<double>(params_.marks_period_s))
    saveMarks();
  const auto ids = mesher_.semanticIds();
  std::string persist_error;
  {
    std::lock_guard<std::mutex> lock(journal_mutex_);
    persist_error = persist_error_;
  }
  // The one place the health state is derived: journal, checkpoint and marks errors alike.
  service_.setDegraded(!persist_error.empty() || !marks_error_.empty());
  service_.setStatus(std::to_string(ids.size()) + " semantics, " + std::to_string(received_points_.load()) +
                     " semantic points received" + (persist_error.empty() ? "" : "; PERSISTENCE FAILING: " + persist_error) +
                     (marks_error_.empty() ? "" : "; CAMERA MARKS NOT SAVED: " + marks_error_));
}

}  // namespace swap::meshing
