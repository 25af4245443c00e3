#include "planner/planner_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/params.hpp"

namespace swap::planner {

namespace {

core::Vec3 vec3(const core::Config& c, const std::string& key, core::Range range = {}) {
  const auto v = c.getDoubles(key, 3, range);
  return {v[0], v[1], v[2]};
}

swap::msgs::planner::PlanStatus statusOf(PlanOutcome o) {
  switch (o) {
    case PlanOutcome::kFound: return swap::msgs::planner::PLAN_FOUND;
    case PlanOutcome::kNoGain: return swap::msgs::planner::PLAN_NO_GAIN;
    case PlanOutcome::kNoPath: return swap::msgs::planner::PLAN_NO_PATH;
    case PlanOutcome::kMapNotReady: return swap::msgs::planner::PLAN_MAP_NOT_READY;
  }
  return swap::msgs::planner::PLAN_NO_PATH;
}

}  // namespace

PlannerNodeParams PlannerNodeParams::fromConfig(const core::Config& c) {
  PlannerNodeParams p;
  const auto mode = c.getChoice("mode", {"swap", "gbplanner", "gbplanner_mod"});
  p.mode = mode == "swap" ? PlannerMode::kSwap : mode == "gbplanner" ? PlannerMode::kGbplanner : PlannerMode::kGbplannerMod;
  // The ranges of the collision, exploration, gain and hole coverage parameters are their
  // validate()'s, declared once there and checked at the end under each one's section.
  p.collision.robot_size = vec3(c, "robot.size");
  p.collision.margin = c.getDouble("robot.margin");
  p.collision.step = c.getDouble("collision.step");
  p.collision.clear_radius = c.getDouble("collision.clear_radius");
  auto& e = p.exploration;
  e.local_half_extent = vec3(c, "exploration.local_half_extent");
  e.max_vertices = c.getWhole("exploration.max_vertices");
  e.max_samples = c.getWhole("exploration.max_samples");
  e.edge_min = c.getDouble("exploration.edge_min");
  e.edge_max = c.getDouble("exploration.edge_max");
  e.max_neighbours = c.getWhole("exploration.max_neighbours");
  e.lambda_length = c.getDouble("exploration.lambda_length");
  e.lambda_direction = c.getDouble("exploration.lambda_direction");
  e.min_local_gain_m3 = c.getDouble("exploration.min_local_gain_m3");
  e.frontier_gain_m3 = c.getDouble("exploration.frontier_gain_m3");
  e.min_local_gain_m2 = c.getDouble("exploration.min_local_gain_m2");
  e.frontier_gain_m2 = c.getDouble("exploration.frontier_gain_m2");
  e.frontier_spacing = c.getDouble("exploration.frontier_spacing");
  e.lambda_global = c.getDouble("exploration.lambda_global");
  e.max_local_path = c.getDouble("exploration.max_local_path");
  e.speed = c.getDouble("exploration.speed");
  e.homing_speed = c.getDouble("exploration.homing_speed");
  e.home_reserve_s = c.getDouble("exploration.home_reserve_s");
  e.seed = static_cast<uint64_t>(c.getInt("seed", {0, 1e15}));  // the planners take any seed: a file's range
  // The volumetric gain sees what the range sensor sees, up to depth_range (within its range).
  p.sensor = sensor::loadRangeSensor(c);
  p.gain.depth_sensor.hfov = core::degToRad(p.sensor.horizontal_fov_deg);
  p.gain.depth_sensor.vfov = core::degToRad(p.sensor.verticalFovDeg());
  p.gain.depth_sensor.elevation = core::degToRad(p.sensor.centreElevationDeg());
  p.gain.depth_sensor.range = std::min(c.getDouble("gain.depth_range"), p.sensor.max_range_m);
  p.gain.camera.hfov = core::degToRad(c.getDouble("gain.camera_hfov_deg"));
  p.gain.camera.vfov = core::degToRad(c.getDouble("gain.camera_vfov_deg"));
  p.gain.camera.range = c.getDouble("gain.camera_range");
  p.gain.ray_step = core::degToRad(c.getDouble("gain.ray_step_deg"));
  p.validate_with_fcl = c.getBool("collision.validate_with_fcl");
  p.max_time_budget_s = c.getDouble("max_time_budget_s", {0, 3600});
  auto& in = p.inspection;
  in.candidate_tours = c.getWhole("inspection.candidate_tours");
  in.top_share = c.getDouble("inspection.top_share");
  in.graph_vertices = c.getWhole("inspection.graph_vertices");
  in.roadmap_density = c.getDouble("inspection.roadmap_density");
  in.max_roadmap_vertices = c.getWhole("inspection.max_roadmap_vertices");
  in.viewpoint_samples = c.getWhole("inspection.viewpoint_samples");
  in.yaw_samples = c.getWhole("inspection.yaw_samples");
  in.tries_per_face = c.getWhole("inspection.tries_per_face");
  in.candidate_rounds = c.getWhole("inspection.candidate_rounds");
  in.edge_max = c.getDouble("inspection.edge_max");
  in.box_margin = c.getDouble("inspection.box_margin");
  in.min_view_distance = c.getDouble("inspection.min_view_distance");
  in.speed = p.exploration.speed;
  in.yaw_rate = core::degToRad(c.getDouble("inspection.yaw_rate_dps"));
  in.tsp_time_ms = c.getDouble("inspection.tsp_time_ms");
  in.min_tour_share = c.getDouble("inspection.min_tour_share");
  in.cover_share = c.getDouble("inspection.cover_share");
  in.acceleration = c.getDouble("inspection.acceleration_mps2");
  in.camera.hfov = p.gain.camera.hfov;
  in.camera.vfov = p.gain.camera.vfov;
  in.camera.theta_max = core::degToRad(c.getDouble("inspection.theta_i_max_deg"));
  p.r_min_px_per_cm2 = c.getDouble("inspection.r_min_px_per_cm2", {1e-4, 1e6});
  // Until the first camera view tells the image size, l_max is the config's.
  in.camera.l_max = c.getDouble("inspection.l_max");
  in.seed = p.exploration.seed;
  auto& hc = p.hole_coverage;
  hc.d_v_max = c.getDouble("hole_coverage.d_v_max");
  hc.d_v_min = c.getDouble("hole_coverage.d_v_min");
  hc.theta_h_max = core::degToRad(c.getDouble("hole_coverage.theta_h_max_deg"));
  hc.sensor = p.gain.depth_sensor;
  hc.samples_per_edge = c.getWhole("hole_coverage.samples_per_edge");
  hc.max_edges = c.getWhole("hole_coverage.max_edges");
  hc.graph_vertices = c.getWhole("hole_coverage.graph_vertices");
  hc.edge_max = p.exploration.edge_max;
  hc.speed = p.exploration.speed;
  hc.seed = p.exploration.seed;
  core::validateConfig(c, [&] { p.collision.validate(); });
  core::validateConfig(c, [&] { p.exploration.validate(); }, "exploration.");
  core::validateConfig(c, [&] { p.gain.validate(); }, "gain.");
  core::validateConfig(c, [&] { p.inspection.validate(); }, "inspection.");
  // After the gain and the exploration: its sensor, edge_max and speed are theirs.
  core::validateConfig(c, [&] { p.hole_coverage.validate(); }, "hole_coverage.");
  return p;
}

PlannerNode::PlannerNode(dds::Service& service, const core::Config& config)
    : service_(service), params_(PlannerNodeParams::fromConfig(config)) {
  spdlog::info("range sensor {}: the volumetric gain's field of view to {:.1f} m", params_.sensor.describe(),
               params_.gain.depth_sensor.range);
  exploration_ = std::make_unique<ExplorationPlanner>(
      params_.exploration, params_.collision, params_.gain,
      params_.mode == PlannerMode::kGbplannerMod ? GainKind::kSurface : GainKind::kVolumetric);
  inspection_ = std::make_unique<InspectionPlanner>(params_.inspection, params_.collision);
  hole_coverage_ = std::make_unique<HoleCoveragePlanner>(params_.hole_coverage, params_.collision);
  auto& dp = service.participant();
  results_ = std::make_unique<dds::Writer<msgs::planner::PlanResultPubSubType>>(dp, dds::topics::kPlanResult);
  // Map and camera input waits for the grid while a plan holds it, on the grid thread: a DDS
  // listener that waited would stall every sample and acknowledgement to this participant.
  snapshots_ = std::make_unique<dds::Reader<msgs::mapping::MapSnapshotPubSubType>>(
      dp, dds::topics::kMapSnapshot, [this](const msgs::mapping::MapSnapshot& s, const dds::fdds::SampleInfo& info) {
        onGridInput({[this, s, sender = service_.participant().senderIdentity(info)] {
                       if (const auto why = onSnapshot(s); !why.empty())
                         service_.participant().reject(dds::topics::kMapSnapshot.name, sender, why);
                     },
                     s.octree().size(), true});
      });
  updates_ = std::make_unique<dds::Reader<msgs::mapping::MapUpdatePubSubType>>(
      dp, dds::topics::kMapUpdate, [this](const msgs::mapping::MapUpdate& u, const dds::fdds::SampleInfo& info) {
        onGridInput({[this, u, sender = service_.participant().senderIdentity(info)] {
                       if (const auto why = onUpdate(u); !why.empty())
                         service_.participant().reject(dds::topics::kMapUpdate.name, sender, why);
                     },
                     u.keys().size() * (sizeof(uint64_t) + sizeof(float)), false});
      });
  cameras_ = std::make_unique<dds::Reader<msgs::sensor::CameraViewPubSubType>>(
      dp, dds::topics::kCamera, [this](const msgs::sensor::CameraView& v, const dds::fdds::SampleInfo&) {
        onGridInput({[this, v] { onCamera(v); }, sizeof(v), false});
      });
  requests_ = std::make_unique<dds::Reader<msgs::planner::PlanRequestPubSubType>>(
      dp, dds::topics::kPlanRequest,
      [this](const msgs::planner::PlanRequest& r, const dds::fdds::SampleInfo& info) { onRequest(r, info); });
  meshes_reader_ = std::make_unique<dds::Reader<msgs::semantic::SemanticMeshPubSubType>>(
      dp, dds::topics::kSemanticMesh, [this](const msgs::semantic::SemanticMesh& m, const dds::fdds::SampleInfo&) { onMesh(m); });
  worker_ = std::thread([this] { work(); });
  grid_worker_ = std::thread([this] { applyGridInput(); });
  service.setStatus("waiting for the map");
}

PlannerNode::~PlannerNode() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  grid_input_cv_.notify_all();
  requests_.reset();
  meshes_reader_.reset();
  cameras_.reset();
  updates_.reset();
  snapshots_.reset();
  worker_.join();
  grid_worker_.join();
  spdlog::info("plan compute [ms]: {}", computeTimeSummary());
}

void PlannerNode::onGridInput(GridInput input) {
  std::size_t dropped = 0;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (input.snapshot) {
      const auto older =
          std::find_if(grid_input_.begin(), grid_input_.end(), [](const GridInput& i) { return i.snapshot; });
      if (older != grid_input_.end()) {
        grid_input_bytes_ -= older->bytes;
        grid_input_.erase(older);
      }
    }
    grid_input_bytes_ += input.bytes;
    grid_input_.push_back(std::move(input));
    for (auto it = grid_input_.begin(); grid_input_bytes_ > kMaxGridInputBytes && it != grid_input_.end();) {
      if (it->snapshot || std::next(it) == grid_input_.end()) {
        ++it;
        continue;
      }
      grid_input_bytes_ -= it->bytes;
      it = grid_input_.erase(it);
      ++dropped;
    }
  }
  if (dropped > 0)
    grid_input_dropped_.record("the oldest beyond " + std::to_string(kMaxGridInputBytes >> 20) + " MB queued", dropped);
  grid_input_cv_.notify_one();
}

void PlannerNode::applyGridInput() {
  for (;;) {
    std::function<void()> apply;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      grid_input_cv_.wait(lock, [this] { return stopping_ || !grid_input_.empty(); });
      if (stopping_) return;
      apply = std::move(grid_input_.front().apply);
      grid_input_bytes_ -= grid_input_.front().bytes;
      grid_input_.pop_front();
    }
    apply();  // takes grid_mutex_
  }
}

std::string PlannerNode::onSnapshot(const msgs::mapping::MapSnapshot& snapshot) {
  // Lock order everywhere: the grid, then the replica (planning holds both).
  std::lock_guard<std::mutex> lock(grid_mutex_);
  std::string why;
  const auto r = replica_.applySnapshot(snapshot, &why);
  if (r == map::MapReplica::Result::kRejected) return why;
  if (r != map::MapReplica::Result::kApplied) return "";
  const auto bounds = replica_.bounds();
  if (!grid_ || (grid_->bounds().min - bounds.min).norm() > 1e-9 || (grid_->bounds().max - bounds.max).norm() > 1e-9 ||
      std::abs(grid_->resolution() - replica_.resolution()) > 1e-12) {
    grid_ = std::make_unique<OccupancyGrid>(bounds, replica_.resolution());
  }
  replica_.read([&](const octomap::OcTree& tree) { grid_->assign(tree); });
  return "";
}

std::string PlannerNode::onUpdate(const msgs::mapping::MapUpdate& update) {
  // One update path: the replica decodes each voxel once and the grid follows through the sink,
  // for this update and any buffered ones it releases.
  std::lock_guard<std::mutex> lock(grid_mutex_);
  std::string why;
  const auto r = replica_.applyUpdate(update, &why, [this](const octomap::OcTreeKey& key, float, bool occupied) {
    if (grid_) grid_->set(key, occupied ? Cell::kOccupied : Cell::kFree);
  });
  if (r == map::MapReplica::Result::kRejected) return why;
  service_.recordSensorLag(update.header().stamp_ns());
  return "";
}

void PlannerNode::onMesh(const msgs::semantic::SemanticMesh& mesh) {
  SemanticModel model;
  model.id = mesh.semantic_id();
  for (const auto& v : mesh.vertices()) model.vertices.emplace_back(v.x(), v.y(), v.z());
  for (const auto& f : mesh.faces()) model.faces.push_back({f.v0(), f.v1(), f.v2()});
  model.inspected.assign(mesh.face_inspected().begin(), mesh.face_inspected().end());
  for (const auto& hole : mesh.holes())
    for (const auto e : hole.edges())
      if (e < mesh.boundary_edges().size()) {
        const auto& be = mesh.boundary_edges()[e];
        model.hole_edges.push_back({be.v0(), be.v1(), be.face()});
      }
  const auto& box = mesh.bounding_box();
  model.box_pose.position = core::Vec3(box.pose().position().x(), box.pose().position().y(), box.pose().position().z());
  model.box_pose.orientation = core::Quat(box.pose().orientation().w(), box.pose().orientation().x(),
                                          box.pose().orientation().y(), box.pose().orientation().z());
  model.box_half_extent = core::Vec3(box.half_extent().x(), box.half_extent().y(), box.half_extent().z());
  if (const auto problem = model.validate(); !problem.empty() || !model.box_pose.orientation.coeffs().allFinite() ||
                                             model.box_pose.orientation.norm() < 1e-6) {
    spdlog::warn("semantic mesh {} rejected: {}", mesh.semantic_id(), problem.empty() ? "bad bounding box" : problem);
    return;
  }
  model.box_pose.orientation.normalize();
  std::lock_guard<std::mutex> lock(meshes_mutex_);
  meshes_[model.id] = std::move(model);
}

void PlannerNode::onCamera(const msgs::sensor::CameraView& view) {
  if (!have_camera_intrinsics_ && view.width_px() > 0 && view.height_px() > 0 && view.hfov() > 0 && view.hfov() < M_PI &&
      view.vfov() > 0 && view.vfov() < M_PI && std::isfinite(view.min_pitch()) && std::isfinite(view.max_pitch()) &&
      -M_PI / 2 - 1e-9 <= view.min_pitch() && view.min_pitch() <= view.max_pitch() && view.max_pitch() <= M_PI / 2 + 1e-9) {
    // The inspection distance follows from r_min and the camera that actually flies.
    std::lock_guard<std::mutex> lock(grid_mutex_);
    auto p = params_.inspection;
    p.camera.hfov = view.hfov();
    p.camera.vfov = view.vfov();
    p.camera.min_pitch = view.min_pitch();
    p.camera.max_pitch = view.max_pitch();
    p.camera.l_max = std::min(view.max_range(), InspectionCamera::lMaxFor(params_.r_min_px_per_cm2, view.width_px(),
                                                                          view.height_px(), view.hfov(), view.vfov()));
    if (p.min_view_distance >= p.camera.l_max) p.min_view_distance = 0.5 * p.camera.l_max;
    inspection_ = std::make_unique<InspectionPlanner>(p, params_.collision);
    have_camera_intrinsics_ = true;
    spdlog::info("inspection camera: {:.0f} x {:.0f} deg, l_max {:.2f} m, gimbal pitch {:.0f}..{:.0f} deg",
                 core::radToDeg(p.camera.hfov), core::radToDeg(p.camera.vfov), p.camera.l_max,
                 core::radToDeg(p.camera.min_pitch), core::radToDeg(p.camera.max_pitch));
  }
  if (params_.mode != PlannerMode::kGbplannerMod) return;
  const auto& p = view.pose();
  core::Pose pose{core::Vec3(p.position().x(), p.position().y(), p.position().z()),
                  core::Quat(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z())};
  // Fields of view beyond a full turn would cast rays by the billion (hostile or corrupt views).
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite() || !(view.max_range() > 0) ||
      !std::isfinite(view.max_range()) || !(view.hfov() > 0 && view.hfov() <= 2 * M_PI) ||
      !(view.vfov() > 0 && view.vfov() <= M_PI) || pose.orientation.norm() < 1e-6)
    return;
  pose.orientation.normalize();
  std::lock_guard<std::mutex> lock(grid_mutex_);
  if (grid_)
    GainEvaluator::markCameraView(*grid_, pose, {view.hfov(), view.vfov(), view.max_range()}, params_.gain.ray_step);
}

void PlannerNode::onRequest(const msgs::planner::PlanRequest& request, const dds::fdds::SampleInfo& info) {
  // A requester waits for its latest request only: a newer one takes the place of its queued
  // predecessor, which is answered as superseded. A writer flooding requests (a bug, a replay,
  // hostile samples) thus queues at most one plan ahead of the supervisor's.
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    const auto writer = info.sample_identity.writer_guid();
    const auto queued = std::find_if(queue_.begin(), queue_.end(), [&](const Queued& q) { return q.writer == writer; });
    if (queued == queue_.end()) {
      queue_.push_back({request, writer});
    } else {
      superseded_.emplace_back(std::move(queued->request), request.request_id());
      queued->request = request;
    }
  }
  queue_cv_.notify_one();
}

namespace {

// The planning time a request is granted: its budget within [0 s, max_time_budget_s] (0: the
// first tour only). The work's pledge and the inspection's deadline both derive from it, so no
// plan outlives the pledge by running without a deadline, and no request (a bug, hostile
// samples) holds the planner, and the supervisor's next plan, for longer than the cap.
double grantedBudgetS(const msgs::planner::PlanRequest& request, double max_s) {
  return std::isfinite(request.time_budget()) ? std::clamp(request.time_budget(), 0.0, max_s) : 0.0;
}

// A plan request's granted time as a deadline: it bounds the inspection planner's candidate tours
// (the first is always planned).
std::chrono::steady_clock::time_point deadlineOf(const msgs::planner::PlanRequest& request, double max_s,
                                                 std::chrono::steady_clock::time_point started) {
  return started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(grantedBudgetS(request, max_s)));
}

}  // namespace

void PlannerNode::work() {
  for (;;) {
    msgs::planner::PlanRequest request;
    std::deque<std::pair<msgs::planner::PlanRequest, uint32_t>> superseded;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      superseded.swap(superseded_);
      request = queue_.front().request;
      queue_.pop_front();
    }
    for (const auto& [old, by] : superseded)
      results_->write(unanswered(old, msgs::planner::PLAN_TIMED_OUT,
                                 "superseded by request " + std::to_string(by) + " of the same writer"));
    // A plan is bounded by its request's budget: twice that and 10 s more means the planner hangs,
    // and the service stops beating until the plan ends (Service::pledge).
    const double budget = grantedBudgetS(request, params_.max_time_budget_s);
    const auto pledge = service_.pledge("plan " + std::to_string(request.request_id()),
                                        std::chrono::milliseconds(static_cast<int64_t>(1000 * (2 * budget + 10))));
    auto result = answer(request);
    results_->write(result);
    ++answered_;
    if (const auto b = static_cast<std::size_t>(request.behaviour()); b < compute_ms_.size())
      compute_ms_[b].push_back(1e3 * result.compute_time());
  }
}

std::string PlannerNode::computeTimeSummary() const {
  std::string out;
  for (std::size_t b = 0; b < compute_ms_.size(); ++b) {
    auto ms = compute_ms_[b];
    if (ms.empty()) continue;
    std::sort(ms.begin(), ms.end());
    const auto at = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * ms.size()))]; };
    out += fmt::format("{}{} {} plans, median {:.0f}, p95 {:.0f}, max {:.0f}", out.empty() ? "" : "; ",
                       msgs::name(static_cast<msgs::planner::Behaviour>(b)), ms.size(), at(0.5), at(0.95), ms.back());
  }
  return out.empty() ? "none" : out;
}

namespace {

void writePath(const PlannedPath& path, msgs::planner::PlanResult& result) {
  for (size_t i = 0; i < path.points.size(); ++i) {
    msgs::vehicle::Waypoint w;
    w.x(path.points[i].x());
    w.y(path.points[i].y());
    w.z(path.points[i].z());
    w.yaw(path.yaws[i]);
    if (i < path.pitches.size()) w.camera_pitch(path.pitches[i]);
    result.path().push_back(w);
  }
}

}  // namespace

std::unique_ptr<FclValidator> PlannerNode::exactValidator() {
  if (!params_.validate_with_fcl) return nullptr;
  // The replica's own tree, not a copy: map updates wait while the validator lives (one plan).
  const auto tree = replica_.lockedTree();
  if (!tree) return nullptr;
  return std::make_unique<FclValidator>(tree, params_.collision.robot_size, params_.collision.margin);
}

std::optional<SemanticModel> PlannerNode::meshOf(uint32_t semantic_id) {
  std::lock_guard<std::mutex> lock(meshes_mutex_);
  const auto it = meshes_.find(semantic_id);
  if (it == meshes_.end()) return std::nullopt;
  return it->second;
}

ExplorationResult PlannerNode::planSemantic(const msgs::planner::PlanRequest& request, const SemanticModel& model,
                                            const core::Vec3& start, double yaw,
                                            std::chrono::steady_clock::time_point started,
                                            msgs::planner::PlanResult& result) {
  ExplorationResult planned;
  if (request.behaviour() == msgs::planner::BEHAVIOUR_INSPECTION) {
    const auto r = inspection_->plan(*grid_, model, start, yaw, deadlineOf(request, params_.max_time_budget_s, started),
                                     request.effort());
    planned.outcome = r.outcome;
    planned.reason = r.reason;
    planned.path = r.path;
    planned.cost_s = r.cost_s;
    planned.gain = static_cast<double>(r.faces_covered);
    result.residual_faces(static_cast<uint32_t>(r.residual_faces));
    spdlog::info("inspection of semantic {}{}: {} ({}), {} viewpoints, {:.0f} m, {:.0f} s; covers {} of {} pending "
                 "faces, {} residual; {:.0f} ms",
                 request.semantic_id(), request.effort() > 0 ? fmt::format(" (residual sweep {})", request.effort()) : "",
                 outcomeName(r.outcome), r.reason.empty() ? "-" : r.reason,
                 r.viewpoint_indices.size(), r.path.length(), r.cost_s, r.faces_covered, r.faces_to_inspect,
                 r.residual_faces, 1e3 * r.compute_s);
  } else {
    const auto r = hole_coverage_->plan(*grid_, model, start, yaw);
    planned.outcome = r.outcome;
    planned.reason = r.reason;
    planned.path = r.path;
    planned.cost_s = r.cost_s;
    planned.gain = static_cast<double>(r.edges_served);
  }
  return planned;
}

void PlannerNode::rejectIfColliding(ExplorationResult& planned, const FclValidator* validator,
                                    const core::Vec3& start) const {
  if (!validator || planned.outcome != PlanOutcome::kFound) return;
  if (const auto hit = validator->firstCollision(planned.path.points, params_.collision.step)) {
    planned.outcome = PlanOutcome::kNoPath;
    planned.reason = fmt::format("the planned path failed the exact collision check at ({:.2f}, {:.2f}, {:.2f}), "
                                 "{:.2f} m from the start",
                                 hit->x(), hit->y(), hit->z(), (*hit - start).norm());
    planned.path = {};
  }
}

msgs::planner::PlanResult PlannerNode::resultFor(const msgs::planner::PlanRequest& request) const {
  msgs::planner::PlanResult result;
  result.header().stamp_ns(service_.clock().now());
  result.header().frame_id("world");
  result.header().seq(answered_ + 1);
  result.request_id(request.request_id());
  result.behaviour(request.behaviour());
  result.semantic_id(request.semantic_id());
  return result;
}

msgs::planner::PlanResult PlannerNode::unanswered(const msgs::planner::PlanRequest& request,
                                                  msgs::planner::PlanStatus status, const std::string& reason) {
  auto result = resultFor(request);
  ++answered_;
  result.status(status);
  result.reason(reason);
  return result;
}

msgs::planner::PlanResult PlannerNode::answer(const msgs::planner::PlanRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  auto result = resultFor(request);
  auto finish = [&](msgs::planner::PlanStatus status, const std::string& reason) {
    result.status(status);
    result.reason(reason);
    result.compute_time(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    return result;
  };
  const auto& s = request.start();
  const core::Vec3 start(s.position().x(), s.position().y(), s.position().z());
  const core::Quat q(s.orientation().w(), s.orientation().x(), s.orientation().y(), s.orientation().z());
  if (!start.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-6)
    return finish(msgs::planner::PLAN_INVALID_REQUEST, "start pose is not finite");
  if (!std::isfinite(request.time_budget()))
    return finish(msgs::planner::PLAN_INVALID_REQUEST, "time budget is not finite");
  if (!replica_.ready()) return finish(msgs::planner::PLAN_MAP_NOT_READY, "no map snapshot received yet");

  const double yaw = core::Pose{start, q.normalized()}.yaw();
  ExplorationRequest req{start, yaw, request.mission_time_left(), std::nullopt};
  const core::Vec3 home(request.home_position().x(), request.home_position().y(), request.home_position().z());
  if (home.allFinite() && !home.isZero()) req.home = home;
  ExplorationResult planned;
  {
    std::lock_guard<std::mutex> lock(grid_mutex_);
    if (!grid_) return finish(msgs::planner::PLAN_MAP_NOT_READY, "map grid not built yet");
    const auto validator = exactValidator();
    switch (request.behaviour()) {
      case msgs::planner::BEHAVIOUR_EXPLORATION:
        planned = exploration_->plan(*grid_, req, validator.get());
        break;
      case msgs::planner::BEHAVIOUR_RETURN_HOME:
        planned = exploration_->planHome(*grid_, req);
        break;
      case msgs::planner::BEHAVIOUR_HOLE_COVERAGE:
      case msgs::planner::BEHAVIOUR_INSPECTION: {
        const auto model = meshOf(request.semantic_id());
        // Meshes are latched: one not received yet is on its way (a late or healing pair), an
        // input not ready as the map right after start, retried before it counts as a failure.
        if (!model)
          return finish(msgs::planner::PLAN_MAP_NOT_READY,
                        "no mesh of semantic " + std::to_string(request.semantic_id()) + " received yet");
        planned = planSemantic(request, *model, start, yaw, started, result);
        rejectIfColliding(planned, validator.get(), start);
        if (planned.outcome == PlanOutcome::kFound) exploration_->addTraversedPath(*grid_, planned.path.points);
        break;
      }
      default:
        return finish(msgs::planner::PLAN_INVALID_REQUEST, "unknown behaviour");
    }
  }
  // Valid from anywhere on the path (the supervisor keeps it while the path is flown): the
  // largest estimate over the start and samples of the path.
  std::vector<core::Vec3> along = {start};
  for (size_t i = 0; i < planned.path.points.size(); i += 5) along.push_back(planned.path.points[i]);
  if (!planned.path.points.empty()) along.push_back(planned.path.points.back());
  result.time_to_home(exploration_->globalGraph().size() > 0 ? exploration_->timeToHome(along) : -1.0);
  writePath(planned.path, result);
  result.cost(planned.cost_s);
  result.gain(planned.gain);
  if (planned.homing) result.behaviour(msgs::planner::BEHAVIOUR_RETURN_HOME);
  service_.setStatus("answered " + std::to_string(answered_ + 1) + " requests, " +
                     std::to_string(planned.frontiers) + " frontiers");
  return finish(statusOf(planned.outcome), planned.reason);
}

void PlannerNode::step() {
  if (replica_.ready()) service_.setDegraded(false);
}

}  // namespace swap::planner
