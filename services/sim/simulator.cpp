#include "sim/simulator.hpp"

#include "core/config.hpp"

namespace swap::sim {

SimulatorParams SimulatorParams::fromConfig(const core::Config& c) {
  SimulatorParams p;
  auto& l = p.lidar;
  l.horizontal_fov_deg = c.getDouble("lidar.horizontal_fov_deg", {1, 360});
  l.vertical_fov_deg = c.getDouble("lidar.vertical_fov_deg", {1, 180});
  l.channels = static_cast<int>(c.getInt("lidar.channels", {1, 1024}));
  l.points_per_revolution = static_cast<int>(c.getInt("lidar.points_per_revolution", {1, 16384}));
  l.max_range_m = c.getDouble("lidar.max_range_m", {0.5, 1000});
  l.range_noise_sigma_m = c.getDouble("lidar.range_noise_sigma_m", {0, 1});
  l.rate_hz = c.getDouble("lidar.rate_hz", {0.1, 100});
  l.seed = static_cast<uint64_t>(c.getInt("seed", {0, 1e15}));
  auto& cam = p.camera;
  cam.horizontal_fov_deg = c.getDouble("camera.horizontal_fov_deg", {1, 179});
  cam.vertical_fov_deg = c.getDouble("camera.vertical_fov_deg", {1, 179});
  cam.image_width_px = static_cast<int>(c.getInt("camera.image_width_px", {1, 100000}));
  cam.image_height_px = static_cast<int>(c.getInt("camera.image_height_px", {1, 100000}));
  cam.max_range_m = c.getDouble("camera.max_range_m", {0.1, 1000});
  cam.r_min_px_per_cm2 = c.getDouble("camera.r_min_px_per_cm2", {0.001, 1e6});
  cam.rate_hz = c.getDouble("camera.rate_hz", {0.1, 100});
  auto& v = p.vehicle;
  v.max_speed_mps = c.getDouble("vehicle.max_speed_mps", {0.01, 50});
  v.max_acceleration_mps2 = c.getDouble("vehicle.max_acceleration_mps2", {0.01, 50});
  v.max_yaw_rate_dps = c.getDouble("vehicle.max_yaw_rate_dps", {1, 1000});
  const auto gimbal = c.getDoubles("vehicle.gimbal_pitch_range_deg", 2, {-90, 90});
  v.gimbal_min_pitch_deg = gimbal[0];
  v.gimbal_max_pitch_deg = gimbal[1];
  v.gimbal_rate_dps = c.getDouble("vehicle.gimbal_rate_dps", {1, 1000});
  p.coverage.max_incidence_deg = c.getDouble("coverage.theta_i_max_deg", {1, 90});
  p.coverage.max_element_area_m2 = c.getDouble("coverage.max_element_area_m2", {1e-4, 10});
  p.threads = static_cast<int>(c.getInt("threads", {0, 256}));
  try {
    p.lidar.validate();
    p.camera.validate();
    p.vehicle.validate();
    p.coverage.validate();
  } catch (const std::invalid_argument& e) {
    c.fail("lidar/camera/vehicle/coverage", e.what());
  }
  return p;
}

Simulator::Simulator(World world, SimulatorParams params) : world_(std::move(world)), params_(std::move(params)) {
  caster_ = std::make_unique<RayCaster>(world_.soup, params_.threads);
  lidar_ = std::make_unique<Lidar>(*caster_, params_.lidar);
  camera_ = std::make_unique<CameraModel>(params_.camera);
  params_.vehicle.validate();
  checker_ = std::make_unique<CollisionChecker>(*caster_, params_.vehicle.box_size);
  coverage_ = std::make_unique<CoverageTracker>(world_, *caster_, *camera_, params_.coverage);
  vehicle_ = std::make_unique<VehicleModel>(params_.vehicle, world_.start, checker_.get());
  start_in_collision_ = vehicle_->state().in_collision;
}

void Simulator::resetVehicle(const Pose4& pose, double time_s) {
  vehicle_ = std::make_unique<VehicleModel>(params_.vehicle, pose, checker_.get(), time_s);
  start_in_collision_ = vehicle_->state().in_collision;
}

void Simulator::restore(const VehicleState& vehicle, uint64_t scan_seq, const std::vector<uint32_t>& seen,
                        std::vector<MetricsSample> samples) {
  auto restored = std::make_unique<VehicleModel>(*vehicle_);  // all or nothing: both parts check first
  restored->restore(vehicle);
  coverage_->restoreSeen(seen);
  vehicle_ = std::move(restored);
  scan_seq_ = scan_seq;
  metrics_.restore(std::move(samples));
}

void Simulator::step(double dt) { vehicle_->step(dt); }

SegmentedScan Simulator::scanLidar() {
  return lidar_->scan(vehicle_->state().pose.toIsometry(), scan_seq_++, time());
}

size_t Simulator::takeCameraFrame() {
  const size_t fresh = coverage_->observe(cameraPose());
  const VehicleState& s = vehicle_->state();
  metrics_.add({s.time_s, coverage_->coveredFraction(), s.distance_flown_m, s.collisions});
  return fresh;
}

}  // namespace swap::sim
