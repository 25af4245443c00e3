#include "sim/simulator.hpp"

#include <cstdint>

#include "core/config.hpp"
#include "core/params.hpp"

namespace swap::sim {

SimulatorParams SimulatorParams::fromConfig(const core::Config& c) {
  SimulatorParams p;
  // The sensors', the vehicle's and the coverage's ranges are their validate()'s, declared once
  // there and checked below under each one's section.
  p.lidar.sensor = sensor::loadRangeSensor(c);
  if (const double rate = c.getDouble("lidar_rate_hz", {0, 100}); rate > 0) p.lidar.sensor.rate_hz = rate;
  if (const double wrong = c.getDouble("label_noise", {-1, 1}); wrong >= 0) {  // the segmentation's, for a study
    p.lidar.sensor.noise.unlabelled = wrong / 2;
    p.lidar.sensor.noise.mislabelled = wrong / 2;
  }
  p.lidar.seed = static_cast<uint64_t>(c.getInt("seed", {0, 1e15}));  // the sensor takes any seed: a file's range
  auto& cam = p.camera;
  cam.horizontal_fov_deg = c.getDouble("camera.horizontal_fov_deg");
  cam.vertical_fov_deg = c.getDouble("camera.vertical_fov_deg");
  cam.image_width_px = c.getWhole("camera.image_width_px");
  cam.image_height_px = c.getWhole("camera.image_height_px");
  cam.max_range_m = c.getDouble("camera.max_range_m");
  cam.r_min_px_per_cm2 = c.getDouble("camera.r_min_px_per_cm2");
  cam.rate_hz = c.getDouble("camera.rate_hz");
  auto& v = p.vehicle;
  v.max_speed_mps = c.getDouble("vehicle.max_speed_mps");
  v.max_acceleration_mps2 = c.getDouble("vehicle.max_acceleration_mps2");
  v.max_yaw_rate_dps = c.getDouble("vehicle.max_yaw_rate_dps");
  const auto gimbal = c.getDoubles("vehicle.gimbal_pitch_range_deg", 2);
  v.gimbal_min_pitch_deg = gimbal[0];
  v.gimbal_max_pitch_deg = gimbal[1];
  v.gimbal_rate_dps = c.getDouble("vehicle.gimbal_rate_dps");
  p.coverage.max_incidence_deg = c.getDouble("coverage.theta_i_max_deg");
  p.coverage.max_element_area_m2 = c.getDouble("coverage.max_element_area_m2");
  p.threads = static_cast<int>(c.getInt("threads", {0, 256}));
  core::validateConfig(c, [&] { p.camera.validate(); }, "camera.");
  core::validateConfig(c, [&] { p.vehicle.validate(); }, "vehicle.");
  core::validateConfig(c, [&] { p.coverage.validate(); }, "coverage.");
  return p;
}

Simulator::Simulator(World world, SimulatorParams params) : world_(std::move(world)), params_(std::move(params)) {
  caster_ = std::make_unique<RayCaster>(world_.soup, params_.threads);
  std::vector<int32_t> labels;
  for (const auto& s : world_.semantics()) labels.push_back(s.id);
  lidar_ = std::make_unique<Lidar>(*caster_, params_.lidar, std::move(labels));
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
