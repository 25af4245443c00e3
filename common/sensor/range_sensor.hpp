#pragma once
// The robot's range sensor, declared once (config/sensor.yaml, or a preset in config/sensors/) and
// read by every process that needs it: the simulator casts its rays, the mapping carves free space
// to its range, the planner's volumetric gain and hole viewpoints use its field of view.
//
// Three scan patterns: a spinning lidar (channels evenly spread over an elevation range, columns
// over the azimuth), a non-repetitive rosette (Livox: a different set of directions every frame,
// filling the field of view as frames accumulate) and a pinhole depth camera (a pixel grid).

#include <string>
#include <vector>

#include "core/config.hpp"

namespace swap::sensor {

enum class Pattern { kSpinning, kRosette, kPinhole };

/// The imperfections the simulator gives the sensor's returns (all off by default). The mapping
/// and the planner never read them: a real sensor does not say its noise.
struct RangeNoise {
  double sigma_m = 0;             ///< [m] range noise, constant part (1 sigma)
  double sigma_per_m = 0;         ///< [m/m] growing with range (time of flight)
  double sigma_per_m2 = 0;        ///< [m/m^2] growing with range squared (stereo depth)
  double dropout = 0;             ///< share of returns missing at random
  double grazing_limit_deg = 90;  ///< returns at a larger incidence angle are missing (90 = none)
  double mixed_pixels = 0;        ///< share of returns at a depth edge placed between the two surfaces
  double edge_jump_m = 0.5;       ///< [m] a range step to the neighbouring ray this large is an edge
  double unlabelled = 0;          ///< share of semantic points the segmentation leaves unlabelled
  double mislabelled = 0;         ///< share of semantic points given another semantic's label

  bool any() const;
  /// [m] the range noise at `range`.
  double sigma(double range) const { return sigma_m + sigma_per_m * range + sigma_per_m2 * range * range; }
};

struct RangeSensor {
  std::string name = "paper";
  Pattern pattern = Pattern::kSpinning;
  double horizontal_fov_deg = 360;  ///< spinning, rosette: azimuth span; pinhole: the image's
  double min_elevation_deg = -45;   ///< lowest ray above the sensor's horizontal plane
  double max_elevation_deg = 45;    ///< highest (pinhole: symmetric, the image's vertical FOV)
  int channels = 64;                ///< spinning: beams; pinhole: image rows
  int columns = 1024;        ///< spinning: points per revolution; pinhole: image columns; rosette: points per frame
  int cast_stride = 1;       ///< pinhole: the simulator casts every n-th row and column
  double min_range_m = 0.3;  ///< shorter returns are dropped (blind zone, the robot itself)
  double max_range_m = 50;   ///< longer returns only clear free space
  double rate_hz = 10;       ///< frames per second
  RangeNoise noise;

  /// Throws core::ParamError naming the sensor file's key.
  void validate() const;
  /// From a sensor file; core::ConfigError names the file and key (unknown keys included).
  static RangeSensor fromConfig(const core::Config& c);

  double verticalFovDeg() const { return max_elevation_deg - min_elevation_deg; }
  /// Sees all around (azimuth 360 deg): the first column follows the last.
  bool allAround() const { return horizontal_fov_deg >= 360.0; }
  /// [deg] the elevation the field of view is centred on (0 for a symmetric one).
  double centreElevationDeg() const { return 0.5 * (min_elevation_deg + max_elevation_deg); }
  /// Rays per frame as the simulator casts them.
  size_t raysPerFrame() const;
  /// One line: "os0-128: spinning 128 x 1024, 360 x 90 deg (-45..45), 0.3-50 m, 10 Hz".
  std::string describe() const;
};

const char* patternName(Pattern p);

/// The presets shipped in <data dir>/sensors/ (their file names without .yaml), sorted.
std::vector<std::string> presetNames();

/// The sensor a service uses, by its config's `sensor` key: empty = sensor.yaml (found as a
/// service's config: $SWAP_SENSOR_CONFIG, /etc/swap/sensor.yaml, the data dir); a preset's name
/// (sensors/NAME.yaml); else a file path. A missing preset or file is a ConfigError on `sensor`.
RangeSensor loadRangeSensor(const core::Config& service_config);
/// The same for a choice given directly ("" = sensor.yaml).
RangeSensor loadRangeSensor(const std::string& choice);

}  // namespace swap::sensor
