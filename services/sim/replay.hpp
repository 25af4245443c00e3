// Offline replay: fly a path file through a world with the vehicle model, take camera frames at a
// fixed rate, and write the ground-truth metrics (metrics.csv, summary.json). No DDS, no sleeps.
#pragma once

#include "sim/camera.hpp"
#include "sim/coverage.hpp"
#include "sim/metrics.hpp"
#include "sim/vehicle.hpp"

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swap::sim {

/// Bad command line; the message says which argument.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A path CSV could not be read; the message names file and line.
class PathFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Path file contents: waypoints (flown with the vehicle model) or, with a `t` column, a timed
/// trajectory (the vehicle is placed on it exactly, for replaying recorded flights).
struct PathFile {
  bool timed = false;
  std::vector<double> times_s;  ///< only when timed, strictly increasing
  std::vector<Pose4> poses;     ///< yaw in radians
  std::vector<double> camera_pitches;  ///< [rad] per pose (> 0 looks up) with a pitch column, else empty
};

/// Reads `t,x,y,z,yaw` or `x,y,z,yaw` rows (optional header line, '#' comments, yaw in radians);
/// with a header, a last column `pitch` gives the camera's gimbal pitch per row [rad] (a path of
/// any planner, `swapctl export`'s path.csv among them, is then flown with its camera as flown).
PathFile loadPathCsv(const std::string& path);
/// Same from text; `name` is used in error messages.
PathFile parsePathCsv(const std::string& text, const std::string& name);

/// Options of `swap_sim` replay mode.
struct ReplayOptions {
  std::string world_path;
  std::string path_csv;
  std::string out_dir;
  bool describe = false;  ///< only print the world report (world_check.hpp) as JSON
  uint64_t seed = 1;
  double dt_s = 0.02;
  double max_time_s = 7200.0;
  CameraParams camera;
  VehicleParams vehicle;
  CoverageParams coverage;
};

/// Usage text of the replay command line.
std::string replayUsage();
/// Parses `--world W --path P --out DIR [--camera-rate HZ] [--seed S] ...` or `--world W --describe`;
/// throws UsageError.
/// Sets `help` instead when --help is given.
ReplayOptions parseReplayArgs(const std::vector<std::string>& args, bool* help = nullptr);

/// Outcome of a replay (also written to summary.json).
using ReplayResult = RunSummary;

/// Runs the replay and writes out_dir/metrics.csv and out_dir/summary.json.
/// Throws WorldError, MeshFileError, PathFileError, std::invalid_argument on bad inputs.
ReplayResult runReplay(const ReplayOptions& options);

/// The whole command: parse, run, report; returns the process exit code (0 ok, 2 bad input, 1 other).
int replayMain(const std::vector<std::string>& args);

}  // namespace swap::sim
