#include "sensor/range_sensor.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "core/params.hpp"

namespace swap::sensor {

bool RangeNoise::any() const {
  return sigma_m > 0 || sigma_per_m > 0 || sigma_per_m2 > 0 || dropout > 0 || grazing_limit_deg < 90 ||
         mixed_pixels > 0 || unlabelled > 0 || mislabelled > 0;
}

const char* patternName(Pattern p) {
  switch (p) {
    case Pattern::kSpinning:
      return "spinning";
    case Pattern::kRosette:
      return "rosette";
    case Pattern::kPinhole:
      return "pinhole";
  }
  return "?";
}

void RangeSensor::validate() const {
  const bool pinhole = pattern == Pattern::kPinhole;
  core::ParamCheck()
      .range("horizontal_fov_deg", horizontal_fov_deg, {1, pinhole ? 170.0 : 360.0})
      .range("elevation_deg", min_elevation_deg, {-90, 90})
      .range("elevation_deg", max_elevation_deg, {-90, 90})
      .rule("elevation_deg", min_elevation_deg < max_elevation_deg, "[min, max] with min < max")
      .rule("elevation_deg", !pinhole || std::abs(min_elevation_deg + max_elevation_deg) < 1e-9,
            "a pinhole camera's is symmetric: [-v/2, v/2]")
      .rule("elevation_deg", !pinhole || verticalFovDeg() <= 170, "a pinhole camera's spans at most 170 deg")
      .range("channels", channels, {1, 4096})
      .range("columns", columns, {1, 1 << 20})
      .range("cast_stride", cast_stride, {1, 64})
      .range("range_m", min_range_m, {0, 100})
      .range("range_m", max_range_m, {0.5, 1000})
      .rule("range_m", min_range_m < max_range_m, "[min, max] with min < max")
      .range("rate_hz", rate_hz, {0.1, 100})
      .range("noise.sigma_m", noise.sigma_m, {0, 1})
      .range("noise.sigma_per_m", noise.sigma_per_m, {0, 0.1})
      .range("noise.sigma_per_m2", noise.sigma_per_m2, {0, 0.1})
      .range("noise.dropout", noise.dropout, {0, 1})
      .range("noise.grazing_limit_deg", noise.grazing_limit_deg, {1, 90})
      .range("noise.mixed_pixels", noise.mixed_pixels, {0, 1})
      .range("noise.edge_jump_m", noise.edge_jump_m, {0.01, 100})
      .range("noise.unlabelled", noise.unlabelled, {0, 1})
      .range("noise.mislabelled", noise.mislabelled, {0, 1})
      .rule("noise.mislabelled", noise.unlabelled + noise.mislabelled <= 1, "unlabelled + mislabelled must be <= 1")
      .done();
  // A frame's rays are cast and published at once: bounded so one frame stays one sample.
  if (raysPerFrame() > (size_t(1) << 22))
    throw core::ParamError("columns",
                           std::to_string(raysPerFrame()) + " rays per frame (at most 4194304: raise cast_stride)");
}

RangeSensor RangeSensor::fromConfig(const core::Config& c) {
  RangeSensor s;
  s.name = c.getString("name");
  const auto pattern = c.getChoice("pattern", {"spinning", "rosette", "pinhole"});
  s.pattern = pattern == "rosette" ? Pattern::kRosette : pattern == "pinhole" ? Pattern::kPinhole : Pattern::kSpinning;
  s.horizontal_fov_deg = c.getDouble("horizontal_fov_deg");
  const auto el = c.getDoubles("elevation_deg", 2);
  s.min_elevation_deg = el[0];
  s.max_elevation_deg = el[1];
  s.channels = c.getWhole("channels");
  s.columns = c.getWhole("columns");
  s.cast_stride = static_cast<int>(c.getInt("cast_stride", 1, {1, 64}));
  const auto range = c.getDoubles("range_m", 2);
  s.min_range_m = range[0];
  s.max_range_m = range[1];
  s.rate_hz = c.getDouble("rate_hz");
  auto& n = s.noise;
  n.sigma_m = c.getDouble("noise.sigma_m", 0.0);
  n.sigma_per_m = c.getDouble("noise.sigma_per_m", 0.0);
  n.sigma_per_m2 = c.getDouble("noise.sigma_per_m2", 0.0);
  n.dropout = c.getDouble("noise.dropout", 0.0);
  n.grazing_limit_deg = c.getDouble("noise.grazing_limit_deg", 90.0);
  n.mixed_pixels = c.getDouble("noise.mixed_pixels", 0.0);
  n.edge_jump_m = c.getDouble("noise.edge_jump_m", 0.5);
  n.unlabelled = c.getDouble("noise.unlabelled", 0.0);
  n.mislabelled = c.getDouble("noise.mislabelled", 0.0);
  core::validateConfig(c, [&] { s.validate(); });
  c.rejectUnknownKeys();
  return s;
}

size_t RangeSensor::raysPerFrame() const {
  if (pattern != Pattern::kPinhole) return size_t(channels) * size_t(columns);
  const auto strided = [&](int n) { return size_t((n + cast_stride - 1) / cast_stride); };
  return strided(channels) * strided(columns);
}

std::string RangeSensor::describe() const {
  char line[256];
  std::snprintf(
      line, sizeof(line), "%s: %s %d x %d%s, %.0f x %.0f deg (%.0f..%.0f), %.1f-%.0f m, %.0f Hz%s", name.c_str(),
      patternName(pattern), pattern == Pattern::kRosette ? 1 : channels, columns,
      pattern == Pattern::kPinhole && cast_stride > 1 ? (" (every " + std::to_string(cast_stride) + ")").c_str() : "",
      horizontal_fov_deg, verticalFovDeg(), min_elevation_deg, max_elevation_deg, min_range_m, max_range_m, rate_hz,
      noise.any() ? ", noisy" : "");
  return line;
}

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(core::dataDir() / "sensors", ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

namespace {

std::filesystem::path sensorFile(const std::string& choice, const std::function<void(const std::string&)>& fail) {
  namespace fs = std::filesystem;
  if (choice.empty()) return core::resolveConfigPath("swap_sensor", std::nullopt);
  const auto names = presetNames();
  if (std::find(names.begin(), names.end(), choice) != names.end())
    return core::dataFile(fs::path("sensors") / (choice + ".yaml"));
  if (fs::is_regular_file(choice)) return choice;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  fail("'" + choice + "' is neither a preset (" + list + ") nor a file");
  return {};
}

}  // namespace

RangeSensor loadRangeSensor(const core::Config& service_config) {
  const auto choice = service_config.getString("sensor", "");
  const auto file = sensorFile(choice, [&](const std::string& why) { service_config.fail("sensor", why); });
  return RangeSensor::fromConfig(core::Config::fromFile(file));
}

RangeSensor loadRangeSensor(const std::string& choice) {
  const auto file =
      sensorFile(choice, [&](const std::string& why) { throw core::ConfigError("--sensor", "sensor", why); });
  return RangeSensor::fromConfig(core::Config::fromFile(file));
}

}  // namespace swap::sensor
