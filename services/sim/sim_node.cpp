#include "sim/sim_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "core/file.hpp"
#include "core/json_state.hpp"
#include "core/params.hpp"
#include "sim/sim_checkpoint.hpp"

namespace swap::sim {
namespace {

constexpr double kEps = 1e-9;

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

msgs::common::Pose poseMsg(const Eigen::Isometry3d& t) {
  msgs::common::Pose p;
  p.position().x(t.translation().x());
  p.position().y(t.translation().y());
  p.position().z(t.translation().z());
  const Eigen::Quaterniond q(t.rotation());
  p.orientation().w(q.w());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  return p;
}

}  // namespace

SimNodeParams SimNodeParams::fromConfig(const core::Config& c) {
  SimNodeParams p;
  p.world = c.getString("world");
  p.real_time_factor = c.getDouble("real_time_factor", {0, 1000});
  p.step_s = c.getDouble("step_s", {0.001, 0.5});
  p.state_rate_hz = c.getDouble("state_rate_hz", {0.1, 1000});
  p.duration_s = c.getDouble("duration_s", {0, 1e7});
  p.output_dir = c.getString("output_dir", "");
  p.sync_map = c.getBool("sync.map_updates");
  p.pause_while_planning = c.getBool("sync.pause_while_planning");
  p.sync_timeout_s = c.getDouble("sync.timeout_s", {0.01, 600});
  p.planning_timeout_s = c.getDouble("sync.planning_timeout_s", {0.01, 3600});
  p.planner_lost_s = c.getDouble("sync.planner_lost_s", {0.1, 600});
  p.state_dir = c.getString("state_dir", "");
  p.checkpoint_period_s = c.getDouble("checkpoint_period_s", {0.02, 3600});
  p.vehicle = c.getChoice("vehicle_interface", {"direct", "px4"}, std::string("direct"));
  p.px4 = Px4LinkParams::fromConfig(c);
  p.geofence_margin_m = c.getDouble("geofence_margin_m", {0, 100});
  auto& o = p.odometry;
  o.drift_percent = c.getDouble("odometry.drift_percent");
  o.yaw_drift_deg_per_100m = c.getDouble("odometry.yaw_drift_deg_per_100m");
  o.position_noise_m = c.getDouble("odometry.position_noise_m");
  o.yaw_noise_deg = c.getDouble("odometry.yaw_noise_deg");
  o.wander_m = c.getDouble("odometry.wander_m");
  o.seed = static_cast<uint64_t>(c.getInt("seed", {0, 1e15}));
  core::validateConfig(
      c, [&] { o.validate(); }, "odometry.");
  if (o.any() && p.vehicle == "px4")
    c.fail("odometry",
           "an odometry error is the direct vehicle's (with px4 the emulated PX4's odometry is the estimate)");
  p.sim = SimulatorParams::fromConfig(c);
  p.world = core::resolveDataPath(p.world).string();
  return p;
}

Eigen::Isometry3d SimNode::estimateOf(const Pose4& truth) {
  if (!odometry_) return Eigen::Isometry3d::Identity();
  return odometry_->estimate(truth, estimates_++).toIsometry() * truth.toIsometry().inverse();
}

SimNode::SimNode(dds::Service& service, const core::Config& config)
    : service_(service), params_(SimNodeParams::fromConfig(config)) {
  World world;
  try {
    world = loadWorld(params_.world);
  } catch (const WorldError& e) {
    throw core::ConfigError(config.origin(), "world", e.what());
  }
  sim_ = std::make_unique<Simulator>(std::move(world), params_.sim);
  if (sim_->startInCollision()) spdlog::warn("the start pose of {} is in collision", params_.world);
  auto& dp = service.participant();
  clock_ = std::make_unique<dds::Writer<swap::msgs::sim::ClockPubSubType>>(dp, dds::topics::kClock);
  cloud_ = std::make_unique<dds::Writer<msgs::sensor::SegmentedCloudPubSubType>>(dp, dds::topics::kCloud);
  metrics_ = std::make_unique<dds::Writer<msgs::eval::EvalMetricsPubSubType>>(dp, dds::topics::kEvalMetrics);
  if (params_.vehicle == "direct") {  // with PX4, swap_vehicle_px4 has these topics
    state_ = std::make_unique<dds::Writer<msgs::vehicle::VehicleStatePubSubType>>(dp, dds::topics::kVehicleState);
    camera_ = std::make_unique<dds::Writer<msgs::sensor::CameraViewPubSubType>>(dp, dds::topics::kCamera);
    commands_reader_ = std::make_unique<dds::Reader<msgs::vehicle::PathCommandPubSubType>>(
        dp, dds::topics::kVehicleCommand, [this](const msgs::vehicle::PathCommand& c, const dds::fdds::SampleInfo&) {
          std::lock_guard<std::mutex> lock(command_mutex_);
          commands_.push_back(c);
        });
  }
  map_reader_ = std::make_unique<dds::Reader<msgs::mapping::MapUpdatePubSubType>>(
      dp, dds::topics::kMapUpdate, [this](const msgs::mapping::MapUpdate& u, const dds::fdds::SampleInfo&) {
        explored_volume_ = u.stats().free_m3() + u.stats().occupied_m3();
        uint64_t seen = last_map_stamp_.load();
        while (u.header().stamp_ns() > seen && !last_map_stamp_.compare_exchange_weak(seen, u.header().stamp_ns())) {
        }
      });
  // Heartbeats tell whether a planner is there to answer; a killed or stopped one answers nothing
  // and the clock must not wait out the planning timeout for it.
  health_reader_ = std::make_unique<dds::Reader<msgs::health::HeartbeatPubSubType>>(
      dp, dds::topics::kHealth, [this](const msgs::health::Heartbeat& hb, const dds::fdds::SampleInfo&) {
        if (hb.service() == "swap_planner") planner_beat_ns_ = steadyNs();
      });
  result_reader_ = std::make_unique<dds::Reader<msgs::planner::PlanResultPubSubType>>(
      dp, dds::topics::kPlanResult, [this](const msgs::planner::PlanResult& r, const dds::fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(planning_mutex_);
        open_requests_.answered(r.request_id());
      });
  request_reader_ = std::make_unique<dds::Reader<msgs::planner::PlanRequestPubSubType>>(
      dp, dds::topics::kPlanRequest, [this](const msgs::planner::PlanRequest& r, const dds::fdds::SampleInfo&) {
        // Wait for a request only if its result can reach us: with no result reader matched yet
        // (discovery under way) or no live planner, the clock would stall for nothing. The
        // result reader is created before, and destroyed after, this one.
        if (!result_reader_ || result_reader_->matchedWriters() == 0 || !plannerAlive()) return;
        std::lock_guard<std::mutex> lock(planning_mutex_);
        open_requests_.requested(r.request_id());
      });
  if (params_.vehicle == "px4") {
    if (!params_.state_dir.empty())
      spdlog::warn("vehicle px4: no checkpoint is kept or resumed (the emulated PX4's state is not saved)");
    startPx4();
  } else {
    resume();
  }
  wall_start_ = std::chrono::steady_clock::now();
  sim_start_ = sim_->time();
  spdlog::info("world {}: {} triangles, {} semantics, l_max {:.2f} m", params_.world, sim_->world().soup.size(),
               sim_->world().semantics().size(), sim_->coverage().lMax());
  spdlog::info("range sensor {}", params_.sim.lidar.sensor.describe());
  if (params_.odometry.any()) {
    // From where the vehicle is now (after a resume: the error starts again from the restart).
    odometry_.emplace(params_.odometry);
    odometry_->advance(sim_->vehicle().state().pose.position());
    const auto& o = params_.odometry;
    spdlog::info(
        "odometry error: drift {:.2f} % of distance, yaw {:.2f} deg / 100 m, noise {:.3f} m / {:.2f} deg: "
        "the services see the estimate",
        o.drift_percent, o.yaw_drift_deg_per_100m, o.position_noise_m, o.yaw_noise_deg);
  }
}

SimNode::~SimNode() {
  writeOutputs();           // first: the run's report does not depend on the DDS teardown below
  request_reader_.reset();  // its callback reads result_reader_ and the heartbeat time
  result_reader_.reset();
  health_reader_.reset();
  map_reader_.reset();
  commands_reader_.reset();
  px4_.reset();
  // A requested stop ends the run: the next start is a new one. After a crash or a SIGKILL the
  // checkpoint stays, and the restarted simulator resumes from it; a self-heal (dds/service.hpp)
  // is such a restart, with a checkpoint of this very moment.
  if (!params_.state_dir.empty() && service_.restarting() && params_.vehicle != "px4") {
    saveCheckpoint();
  } else if (!params_.state_dir.empty() && service_.stopping()) {
    std::error_code ec;
    std::filesystem::remove(params_.state_dir + "/checkpoint.json", ec);
  }
}

bool SimNode::publishBlocking(const std::function<bool()>& write) {
  // A full consumer queue makes write() block and fail; wait (clock paused) rather than drop.
  bool warned = false;
  while (!write()) {
    if (service_.stopping()) return false;
    publishClock(true);
    if (!warned) spdlog::info("a consumer lags behind: simulation paused until it catches up");
    warned = true;
  }
  return true;
}

void SimNode::publishClock(bool paused) {
  swap::msgs::sim::Clock tick;
  tick.time_ns(core::secondsToNs(sim_->time()));
  const double wall = secondsSince(wall_start_);
  tick.real_time_factor(wall > 0 ? (sim_->time() - sim_start_) / wall : 0.0);
  tick.paused(paused);
  clock_->write(tick);
}

void SimNode::publishState() {
  const auto& s = sim_->vehicle().state();
  const Eigen::Isometry3d estimate = estimateOf(s.pose);  // the services see the pose estimate
  const Eigen::Isometry3d pose = estimate * s.pose.toIsometry();
  const Eigen::Vector3d velocity = estimate.linear() * s.velocity;
  msgs::vehicle::VehicleState msg;
  msg.header().stamp_ns(core::secondsToNs(s.time_s));
  msg.header().frame_id("world");
  msg.header().seq(++seq_);
  msg.pose(poseMsg(pose));
  msg.velocity().x(velocity.x());
  msg.velocity().y(velocity.y());
  msg.velocity().z(velocity.z());
  msg.yaw(core::wrapAngle(s.pose.yaw + std::atan2(estimate.linear()(1, 0), estimate.linear()(0, 0))));
  msg.path_id(s.path_id);
  msg.path_status(s.path_id == 0 ? msgs::vehicle::PATH_IDLE : s.arrived ? msgs::vehicle::PATH_ARRIVED : msgs::vehicle::PATH_ACTIVE);
  msg.waypoint_index(static_cast<uint32_t>(s.next_waypoint));
  msg.path_progress(s.progress);
  msg.distance_flown(s.distance_flown_m);
  msg.collisions(s.collisions);
  msg.camera_pitch(s.camera_pitch);
  state_->write(msg);
}

bool SimNode::waitFor(const std::function<bool()>& ready, double timeout_s, const char* what) {
  const auto start = std::chrono::steady_clock::now();
  struct Account {  // on every way out
    double& total;
    std::chrono::steady_clock::time_point start;
    ~Account() { total += secondsSince(start); }
  } account{waited_s_[what], start};
  const auto deadline = start + std::chrono::duration<double>(timeout_s);
  auto last_tick = std::chrono::steady_clock::time_point{};
  while (!ready()) {
    if (service_.stopping()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      spdlog::warn("waited {:.1f} s for {}: going on", timeout_s, what);
      return false;
    }
    if (now - last_tick > std::chrono::milliseconds(100)) {
      publishClock(true);
      last_tick = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

int64_t SimNode::steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool SimNode::plannerAlive() const {
  const int64_t beat = planner_beat_ns_.load();
  return beat != 0 && steadyNs() - beat < static_cast<int64_t>(params_.planner_lost_s * 1e9);
}

void SimNode::publishScan() {
  // The scan depends on the pose only, so it is cast while the mapper may still be busy.
  const auto cast_start = std::chrono::steady_clock::now();
  const auto scan = sim_->scanLidar();
  scan_cast_s_ += secondsSince(cast_start);
  // Never outrun the map: the previous scan, if a reader took it, must be integrated first
  // whenever a mapper is matched (not only once its first update arrived: until then the lidar
  // queue would fill and the mapper fall seconds behind).
  if (params_.sync_map && last_scan_stamp_ >= 0 && map_reader_->matchedWriters() > 0) {
    const uint64_t previous = core::secondsToNs(last_scan_stamp_);
    waitFor([&] { return last_map_stamp_.load() >= previous; }, params_.sync_timeout_s, "swap_mapping");
  }
  last_scan_stamp_ = cloud_->matchedReaders() > 0 ? scan.stamp : -1.0;
  msgs::sensor::SegmentedCloud msg;
  msg.header().stamp_ns(core::secondsToNs(scan.stamp));
  msg.header().frame_id("world");
  msg.header().seq(scan.seq);
  // In the estimate's frame, as a robot's driver transforms its scan by the pose estimate.
  const Eigen::Isometry3d estimate = estimateOf(sim_->vehicle().state().pose);
  const Eigen::Isometry3f to_estimate = estimate.cast<float>();
  msg.sensor_pose(poseMsg(estimate * scan.sensor_pose));
  msg.max_range(static_cast<float>(params_.sim.lidar.sensor.max_range_m));
  auto& xyz = msg.xyz();
  xyz.resize(3 * scan.size());
  msg.semantic().resize(scan.size());
  msg.flags().resize(scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f p = odometry_ ? Eigen::Vector3f(to_estimate * scan.points[i]) : scan.points[i];
    xyz[3 * i] = p.x();
    xyz[3 * i + 1] = p.y();
    xyz[3 * i + 2] = p.z();
    msg.semantic()[i] = static_cast<uint16_t>(std::clamp<int32_t>(scan.semantic_ids[i], 0, 65535));
    msg.flags()[i] = scan.no_return[i] ? msgs::sensor::POINT_NO_RETURN : 0;
  }
  publishBlocking([&] { return cloud_->write(msg); });
}

void SimNode::publishCamera() {
  sim_->takeCameraFrame();
  if (!px4_) publishCameraView();
  publishMetrics();
}

void SimNode::publishCameraView() {
  const auto& cam = params_.sim.camera;
  msgs::sensor::CameraView view;
  view.header().stamp_ns(core::secondsToNs(sim_->time()));
  view.header().frame_id("world");
  view.header().seq(sim_->cameraFrames());
  view.pose(poseMsg(estimateOf(sim_->vehicle().state().pose) * sim_->cameraPose()));
  view.hfov(core::degToRad(cam.horizontal_fov_deg));
  view.vfov(core::degToRad(cam.vertical_fov_deg));
  view.width_px(static_cast<uint32_t>(cam.image_width_px));
  view.height_px(static_cast<uint32_t>(cam.image_height_px));
  view.max_range(cam.max_range_m);
  view.min_pitch(core::degToRad(params_.sim.vehicle.gimbal_min_pitch_deg));
  view.max_pitch(core::degToRad(params_.sim.vehicle.gimbal_max_pitch_deg));
  publishBlocking([&] { return camera_->write(view); });
}

void SimNode::publishMetrics() {
  msgs::eval::EvalMetrics m;
  m.header().stamp_ns(core::secondsToNs(sim_->time()));
  m.header().frame_id("world");
  m.header().seq(sim_->cameraFrames());
  m.mission_time(sim_->time());
  m.coverage(sim_->coverage().coveredFraction());
  for (const auto& [id, c] : sim_->coverage().perSemantic()) {
    msgs::eval::SemanticCoverage sc;
    sc.semantic_id(static_cast<uint16_t>(id));
    sc.total_area(c.total_area_m2);
    sc.seen_area(c.seen_area_m2);
    m.semantics().push_back(sc);
  }
  m.explored_volume(explored_volume_.load());
  m.distance_flown(sim_->vehicle().state().distance_flown_m);
  m.collisions(sim_->vehicle().state().collisions);
  metrics_->write(m);
}

void SimNode::applyPathCommands() {
  std::lock_guard<std::mutex> lock(command_mutex_);
  for (const auto& c : commands_) {
    if (c.mode() == msgs::vehicle::PATH_HOLD) {
      sim_->vehicle().hold();
      continue;
    }
    std::vector<Pose4> waypoints;
    std::vector<double> pitches;
    bool finite = true;
    for (const auto& w : c.waypoints()) {
      finite = finite && std::isfinite(w.x()) && std::isfinite(w.y()) && std::isfinite(w.z()) &&
               std::isfinite(w.yaw()) && std::isfinite(w.camera_pitch());
      const Pose4 commanded{w.x(), w.y(), w.z(), w.yaw()};  // in the estimate's frame
      waypoints.push_back(odometry_ && finite ? odometry_->toTruth(commanded) : commanded);
      pitches.push_back(w.camera_pitch());
    }
    if (!finite || waypoints.empty() || c.path_id() == 0) {
      spdlog::warn("path command {} rejected: {}", c.path_id(),
                   !finite ? "non-finite waypoint" : waypoints.empty() ? "no waypoints" : "path id 0");
      continue;
    }
    sim_->vehicle().setPath(waypoints, c.path_id(), pitches);
  }
  commands_.clear();
}

void SimNode::startPx4() {
  // The vehicle stands on whatever lies below the world's start, its box's bottom just clear.
  const auto& start = sim_->world().start;
  const double half_height = params_.sim.vehicle.box_size.z() / 2 + 0.02;
  const RayCaster* caster = &sim_->caster();  // sim_ lives as long as px4_ (no resume with PX4)
  const auto ground = [caster, half_height](const core::Vec3& p) {
    Ray down;
    down.origin = p.cast<float>();
    down.direction = Eigen::Vector3f(0, 0, -1);
    down.max_range = 1000.0f;
    const RayHit hit = caster->cast(down);
    return hit.hit ? p.z() - hit.distance + half_height : -1e9;
  };
  const core::Vec3 home(start.x, start.y, std::max(ground(start.position()), sim_->world().bounds.min().z() + half_height));
  sim_->resetVehicle({home.x(), home.y(), home.z(), start.yaw}, sim_->time());
  px4_ = std::make_unique<Px4Link>(params_.px4, service_.participant().domain(), home, start.yaw, ground);
  spdlog::info("vehicle px4: landed at ({:.2f}, {:.2f}, {:.2f}), {:.2f} m below the world's start", home.x(), home.y(),
               home.z(), start.z - home.z());
}

void SimNode::stepPx4() {
  const double t = sim_->time() + params_.step_s;
  waitFor([&] { return px4_->mayAdvanceTo(t); }, 4 * params_.px4.lockstep_wall_s, "the PX4 companion");
  px4_->step(params_.step_s, t);
  const auto& ap = px4_->autopilot();
  sim_->vehicle().teleport(Pose4::fromPositionYaw(ap.position(), ap.yaw()), t, ap.cameraPitch());
}

void SimNode::countGeofence() {
  const auto& b = sim_->world().bounds;
  const core::Vec3 p = sim_->vehicle().state().pose.position();
  const double m = params_.geofence_margin_m;
  const bool outside = (p.array() < b.min().array() - m).any() || (p.array() > b.max().array() + m).any();
  if (outside && !outside_geofence_) {
    ++geofence_violations_;
    spdlog::warn("geofence: the vehicle left the world's bounds + {:.1f} m at ({:.2f}, {:.2f}, {:.2f})", m, p.x(),
                 p.y(), p.z());
  }
  outside_geofence_ = outside;
}

void SimNode::stepOnce() {
  if (params_.pause_while_planning) {
    // Planning is charged by the supervisor from the planner's reported compute time, so
    // simulated time must not also run on while the planner thinks.
    waitFor(
        [&] {
          std::lock_guard<std::mutex> lock(planning_mutex_);
          if (open_requests_.empty()) return true;
          if (plannerAlive()) return false;
          spdlog::warn("swap_planner heartbeat lost: not waiting for {} open plan request(s)", open_requests_.size());
          return true;
        },
        params_.planning_timeout_s, "swap_planner");
    std::lock_guard<std::mutex> lock(planning_mutex_);
    open_requests_.clear();  // a request that timed out is not waited for again
  }
  const auto collisions_before = sim_->vehicle().state().collisions;
  if (px4_) {
    stepPx4();
  } else {
    applyPathCommands();
    sim_->step(params_.step_s);
    if (odometry_) odometry_->advance(sim_->vehicle().state().pose.position());
  }
  countGeofence();
  const double t = sim_->time();
  // Before anything stamped t goes out, so that a restart never turns the clock back.
  if (!params_.state_dir.empty() && t + kEps >= next_checkpoint_) saveCheckpoint();
  if (sim_->vehicle().state().collisions != collisions_before) {
    const auto& pose = sim_->vehicle().state().pose;
    const auto tri = sim_->collisionChecker().firstCollidingTriangle(pose);
    const auto& world = sim_->world();
    const std::string object =
        tri >= 0 ? world.objects[world.soup.triangle_object[static_cast<size_t>(tri)]].name : std::string("?");
    spdlog::warn("collision at t={:.1f} s, ({:.2f}, {:.2f}, {:.2f}) yaw {:.2f}: robot box touches '{}'", t, pose.x, pose.y,
                 pose.z, pose.yaw, object);
  }
  if (t + kEps >= next_scan_) {
    publishScan();
    next_scan_ += 1.0 / params_.sim.lidar.sensor.rate_hz;
  }
  if (t + kEps >= next_frame_) {
    publishCamera();
    next_frame_ += 1.0 / params_.sim.camera.rate_hz;
  }
  if (t + kEps >= next_state_) {
    if (!px4_) publishState();  // with PX4, swap_vehicle_px4 publishes it from PX4's odometry
    next_state_ += 1.0 / params_.state_rate_hz;
  }
  publishClock(false);
}

void SimNode::step() {
  if (finished_) return;
  const auto wall_begin = std::chrono::steady_clock::now();
  // Run as many steps as the pacing allows, but hand control back at least every 50 ms.
  while (!service_.stopping()) {
    const double wall = secondsSince(wall_start_);
    if (params_.real_time_factor > 0 && sim_->time() - sim_start_ >= wall * params_.real_time_factor) break;
    if (params_.duration_s > 0 && sim_->time() >= params_.duration_s) {
      finished_ = true;
      spdlog::info("simulated {:.1f} s: done", sim_->time());
      service_.requestStop(0);
      break;
    }
    stepOnce();
    if (std::chrono::steady_clock::now() - wall_begin > std::chrono::milliseconds(50)) break;
  }
  const auto& s = sim_->vehicle().state();
  char status[160];
  std::snprintf(status, sizeof(status), "t=%.1f s coverage %.1f%% collisions %u", sim_->time(),
                100.0 * sim_->coverage().coveredFraction(), s.collisions);
  service_.setStatus(status);
}

void SimNode::resume() {
  if (params_.state_dir.empty()) return;
  const std::string path = params_.state_dir + "/checkpoint.json";
  try {
    std::filesystem::create_directories(params_.state_dir);
    const auto cp = loadSimCheckpoint(path);
    if (!cp) {
      spdlog::info("no checkpoint in {}: a fresh start", params_.state_dir);
      return;
    }
    if (cp->world != params_.world || cp->surface_elements != sim_->coverage().elements().size())
      throw core::StateFileError(path + ": belongs to world " + cp->world + " (" + std::to_string(cp->surface_elements) +
                                 " surface elements), not to this one");
    sim_->restore(cp->vehicle, cp->scan_seq, cp->seen, cp->samples);
    seq_ = cp->state_seq;
    next_scan_ = std::max(cp->next_scan_s, cp->resume_at_s);
    next_frame_ = std::max(cp->next_frame_s, cp->resume_at_s);
    next_state_ = std::max(cp->next_state_s, cp->resume_at_s);
    explored_volume_ = cp->explored_volume_m3;
    const auto& p = cp->vehicle.pose;
    spdlog::info("resumed from {}: t={:.2f} s (state of t={:.2f} s), vehicle hovering at ({:.2f}, {:.2f}, {:.2f}), "
                 "coverage {:.1f}%, {} camera frames",
                 path, sim_->time(), cp->taken_at_s, p.x, p.y, p.z, 100.0 * sim_->coverage().coveredFraction(),
                 sim_->cameraFrames());
  } catch (const std::exception& e) {  // StateFileError, or a state that does not fit the simulator
    spdlog::error("checkpoint not resumed: {}; set aside as {}.rejected, starting fresh", e.what(), path);
    std::error_code ec;
    std::filesystem::rename(path, path + ".rejected", ec);
    sim_ = std::make_unique<Simulator>(sim_->world(), params_.sim);  // nothing half restored
  }
  next_checkpoint_ = sim_->time();
}

void SimNode::saveCheckpoint() {
  if (px4_) return;
  SimCheckpoint cp;
  cp.world = params_.world;
  cp.surface_elements = sim_->coverage().elements().size();
  cp.taken_at_s = sim_->time();
  cp.resume_at_s = cp.taken_at_s + params_.checkpoint_period_s;
  cp.vehicle = sim_->vehicle().state();
  cp.scan_seq = sim_->scanSeq();
  cp.state_seq = seq_;
  cp.next_scan_s = next_scan_;
  cp.next_frame_s = next_frame_;
  cp.next_state_s = next_state_;
  cp.explored_volume_m3 = explored_volume_.load();
  cp.seen = sim_->coverage().seenElements();
  cp.samples = sim_->metrics().samples();
  next_checkpoint_ = cp.resume_at_s;
  try {
    saveSimCheckpoint(params_.state_dir + "/checkpoint.json", cp);
    if (checkpoint_failing_) spdlog::info("checkpoint saved again");
    checkpoint_failing_ = false;
  } catch (const core::FileError& e) {
    if (!checkpoint_failing_) spdlog::error("cannot save the checkpoint (the previous one stays): {}", e.what());
    checkpoint_failing_ = true;
  }
  service_.setDegraded(checkpoint_failing_);
}

void SimNode::writeOutputs() {
  if (params_.output_dir.empty()) return;
  try {
    std::filesystem::create_directories(params_.output_dir);
    sim_->metrics().writeCsv(params_.output_dir + "/metrics.csv");
    RunSummary summary;
    summary.world = params_.world;
    summary.mode = "dds";
    summary.vehicle = params_.vehicle;
    summary.geofence_violations = geofence_violations_;
    if (px4_) {
      const auto& ap = px4_->autopilot();
      RunSummary::Px4 r;
      r.release = px4::releaseName(px4_->interface().release);
      r.offboard_entries = ap.offboardEntries();
      r.failsafes = ap.failsafes();
      r.setpoints_while_released = ap.setpointsWhileReleased();
      r.last_setpoint_after_release_s = ap.lastReleasedSetpointS();
      r.failsafe_delays_s = ap.failsafeDelays();
      for (const auto& e : ap.events()) r.events.emplace_back(e.t, e.what);
      const auto timing = px4_->setpointTiming();
      r.setpoint_intervals = timing.intervals;
      r.setpoint_gaps = timing.gaps;
      r.setpoint_interval_p50_ms = timing.p50_ms;
      r.setpoint_interval_p99_ms = timing.p99_ms;
      r.setpoint_interval_max_ms = timing.max_ms;
      summary.px4 = std::move(r);
    }
    summary.completed = finished_;
    summary.duration_s = sim_->time();
    summary.distance_m = sim_->vehicle().state().distance_flown_m;
    summary.collisions = sim_->vehicle().state().collisions;
    summary.start_in_collision = sim_->startInCollision();
    summary.coverage_fraction = sim_->coverage().coveredFraction();
    summary.camera_frames = sim_->cameraFrames();
    summary.camera_rate_hz = params_.sim.camera.rate_hz;
    summary.lidar_rate_hz = params_.sim.lidar.sensor.rate_hz;
    summary.sensor = params_.sim.lidar.sensor.name;
    if (odometry_)
      summary.odometry = {odometry_->distance(), odometry_->positionError(), core::radToDeg(odometry_->yawError())};
    summary.l_max_m = sim_->coverage().lMax();
    summary.seed = params_.sim.lidar.seed;
    summary.semantics = sim_->world().semantics();
    summary.per_semantic = sim_->coverage().perSemantic();
    summary.wall_s["total"] = secondsSince(wall_start_);
    summary.wall_s["casting_lidar_scans"] = scan_cast_s_;
    for (const auto& [what, seconds] : waited_s_) summary.wall_s["waiting_for_" + what] = seconds;
    std::string parts;
    for (const auto& [part, seconds] : summary.wall_s) parts += fmt::format(" {} {:.1f}", part, seconds);
    spdlog::info("wall time [s]:{}", parts);
    writeSummaryJson(summary, params_.output_dir + "/summary.json");
  } catch (const std::exception& e) {
    spdlog::error("cannot write outputs to {}: {}", params_.output_dir, e.what());
  }
}

}  // namespace swap::sim
