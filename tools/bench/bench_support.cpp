#include "bench/bench_support.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/config.hpp"

namespace swap::bench {

std::string defaultWorldFile() { return core::dataFile("worlds/chemical_plant.yaml").string(); }

void addCommonOptions(CLI::App& app) {
  app.option_defaults()->always_capture_default();
  app.add_flag("--json", "accepted for `tools/swap bench NAME --json`: JSON on stdout is the only output");
}

CLI::Option* addWorldOption(CLI::App& app, std::string& world_file) {
  return app.add_option("--world", world_file, "world file (YAML)")->type_name("PATH")->check(CLI::ExistingFile);
}

namespace {

std::string numberText(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

}  // namespace

CLI::Validator atLeast(int min) { return CLI::Range(min, std::numeric_limits<int>::max(), ">= " + std::to_string(min)); }

CLI::Validator atLeast(double min) {
  return CLI::Range(min, std::numeric_limits<double>::infinity(), ">= " + numberText(min));
}

CLI::Validator greaterThan(double min) {
  const std::string bound = numberText(min);
  return CLI::Validator(
      [min, bound](std::string& input) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(input, v) || !(v > min)) return "Value " + input + " is not a number > " + bound;
        return {};
      },
      "> " + bound);
}

Json rounded(double v, int decimals) {
  if (!std::isfinite(v)) return nullptr;
  if (decimals <= 0) {
    const double scale = std::pow(10.0, -decimals);
    const double r = std::round(v / scale) * scale;
    if (std::abs(r) < 9e15) return static_cast<long long>(r);
    return r;
  }
  const double scale = std::pow(10.0, decimals);
  if (std::abs(v * scale) >= 9e15) return v;  // nothing to round at this magnitude
  return std::round(v * scale) / scale;
}

Json significant(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  if (v == 0.0) return 0.0;
  const int decimals = digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(v))));
  if (decimals <= 0) {
    const double scale = std::pow(10.0, -decimals);
    return std::round(v / scale) * scale;  // stays a float, as %g printed it (1.23457e+07)
  }
  return rounded(v, decimals);
}

void printJson(const Json& j, int indent) {
  const std::string text = j.dump(indent, ' ', false, Json::error_handler_t::replace);
  std::printf("%s\n", text.c_str());
  std::fflush(stdout);
}

SimLidarSource::SimLidarSource(const std::string& world_file, size_t scans, Path path, sensor::RangeSensor sensor)
    : world_(sim::loadWorld(world_file)),
      caster_(world_.soup),
      lidar_(caster_, sim::LidarParams{sensor}),
      name_("swap_sim " + sensor.name + " in " + world_file + (path == Path::kFlight ? " (10 Hz flight)" : "")),
      poses_(path == Path::kFlight ? flightPoses(world_, caster_, scans) : lidarPoses(world_, caster_, scans)) {}

mapping::RawCloud SimLidarSource::scan(size_t i) const { return toRawCloud(lidar_.scan(poses_[i], i), maxRangeM()); }

mapping::Bounds SimLidarSource::bounds() const {
  const auto& b = world_.bounds;
  return {octomap::point3d(float(b.min().x()), float(b.min().y()), float(b.min().z())),
          octomap::point3d(float(b.max().x()), float(b.max().y()), float(b.max().z()))};
}

}  // namespace swap::bench
