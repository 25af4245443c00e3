#include "sim/metrics.hpp"

#include <nlohmann/json.hpp>

#include "core/file.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace swap::sim {
void MetricsLog::writeCsv(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "t,coverage_percent,distance_m,collisions\n" << std::fixed;
  for (const auto& s : samples_)
    out << std::setprecision(3) << s.t_s << ',' << std::setprecision(4) << 100.0 * s.coverage_fraction << ','
        << std::setprecision(3) << s.distance_m << ',' << s.collisions << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::string summaryJson(const RunSummary& s) {
  nlohmann::ordered_json semantics = nlohmann::ordered_json::array();
  for (const auto& sem : s.semantics) {
    const auto it = s.per_semantic.find(sem.id);
    semantics.push_back({{"id", sem.id},
                         {"class", sem.semantic_class},
                         {"object", sem.object_name},
                         {"area_m2", sem.area_m2},
                         {"coverage_percent", 100.0 * (it == s.per_semantic.end() ? 0.0 : it->second.fraction())}});
  }
  nlohmann::ordered_json doc = {{"world", s.world},
                                {"path", s.path},
                                {"mode", s.mode},
                                {"completed", s.completed},
                                {"duration_s", s.duration_s},
                                {"distance_m", s.distance_m},
                                {"collisions", s.collisions},
                                {"start_in_collision", s.start_in_collision},
                                {"coverage_percent", 100.0 * s.coverage_fraction},
                                {"camera_frames", s.camera_frames},
                                {"camera_rate_hz", s.camera_rate_hz},
                                {"lidar_rate_hz", s.lidar_rate_hz},
                                {"sensor", s.sensor},
                                {"l_max_m", s.l_max_m},
                                {"seed", s.seed},
                                {"semantics", semantics},
                                {"wall_s", s.wall_s},
                                {"vehicle", s.vehicle},
                                {"geofence_violations", s.geofence_violations}};
  if (s.odometry)
    doc["odometry"] = {{"distance_m", s.odometry->distance_m},
                       {"position_error_m", s.odometry->position_error_m},
                       {"yaw_error_deg", s.odometry->yaw_error_deg}};
  if (s.px4) {
    nlohmann::ordered_json events = nlohmann::ordered_json::array();
    for (const auto& [t, what] : s.px4->events) events.push_back({{"t", t}, {"event", what}});
    doc["px4"] = {{"release", s.px4->release},
                  {"offboard_entries", s.px4->offboard_entries},
                  {"failsafes", s.px4->failsafes},
                  {"failsafe_delays_s", s.px4->failsafe_delays_s},
                  {"setpoints_while_released", s.px4->setpoints_while_released},
                  {"last_setpoint_after_release_s", s.px4->last_setpoint_after_release_s},
                  {"setpoint_interval_ms",
                   {{"count", s.px4->setpoint_intervals},
                    {"p50", s.px4->setpoint_interval_p50_ms},
                    {"p99", s.px4->setpoint_interval_p99_ms},
                    {"max", s.px4->setpoint_interval_max_ms},
                    {"silences", s.px4->setpoint_gaps}}},
                  {"events", events}};
  }
  return doc.dump(2) + "\n";
}

void writeSummaryJson(const RunSummary& s, const std::string& path) {
  try {
    core::writeFileAtomically(path, summaryJson(s));
  } catch (const core::FileError& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace swap::sim
