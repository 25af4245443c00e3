#include "sim/replay.hpp"

#include "core/cli.hpp"

#include "core/config.hpp"

#include "sim/simulator.hpp"
#include "sim/world_check.hpp"
#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

namespace swap::sim {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// Pose (linear position, shortest-arc yaw) and camera pitch (linear, when the file has one) on a
// timed trajectory at time t.
std::pair<Pose4, std::optional<double>> interpolate(const PathFile& path, double t) {
  const auto& ts = path.times_s;
  const auto& pitches = path.camera_pitches;
  const auto row = [&](size_t k) {
    return std::make_pair(path.poses[k], pitches.empty() ? std::nullopt : std::optional<double>(pitches[k]));
  };
  if (t <= ts.front()) return row(0);
  if (t >= ts.back()) return row(ts.size() - 1);
  const size_t i = static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  const double f = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
  const Pose4& a = path.poses[i - 1];
  const Pose4& b = path.poses[i];
  const Pose4 pose{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.z + f * (b.z - a.z),
                   wrapAngle(a.yaw + f * wrapAngle(b.yaw - a.yaw))};
  if (pitches.empty()) return {pose, std::nullopt};
  return {pose, pitches[i - 1] + f * (pitches[i] - pitches[i - 1])};
}

}  // namespace

PathFile parsePathCsv(const std::string& text, const std::string& name) {
  PathFile out;
  std::istringstream in(text);
  std::string line;
  size_t line_no = 0;
  int columns = 0;  // 4 or 5 once known (6 with t and pitch)
  bool has_time = false, has_pitch = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = name + ": line " + std::to_string(line_no);
    const std::string content = trim(line.substr(0, line.find('#')));
    if (content.empty()) continue;
    const auto cells = splitCsv(content);
    // The header, if any, is a first row whose first cell is not a number.
    const bool is_header = columns == 0 && [&] {
      char* end = nullptr;
      std::strtod(cells[0].c_str(), &end);
      return cells[0].empty() || end != cells[0].c_str() + cells[0].size();
    }();
    if (is_header) {
      std::string joined;
      for (const auto& c : cells) joined += (joined.empty() ? "" : ",") + c;
      has_time = joined.rfind("t,", 0) == 0;
      has_pitch = joined.size() >= 6 && joined.compare(joined.size() - 6, 6, ",pitch") == 0;
      const std::string core = joined.substr(has_time ? 2 : 0, joined.size() - (has_time ? 2 : 0) - (has_pitch ? 6 : 0));
      if (core != "x,y,z,yaw")
        throw PathFileError(where + ": header must be '[t,]x,y,z,yaw[,pitch]' (got '" + joined + "')");
      columns = 4 + int(has_time) + int(has_pitch);
      continue;
    }
    if (columns == 0) {
      if (cells.size() != 4 && cells.size() != 5)
        throw PathFileError(where + ": expected 4 (x,y,z,yaw) or 5 (t,x,y,z,yaw) columns, got " + std::to_string(cells.size()));
      columns = static_cast<int>(cells.size());
      has_time = columns == 5;  // without a header: x,y,z,yaw or t,x,y,z,yaw
    }
    if (static_cast<int>(cells.size()) != columns)
      throw PathFileError(where + ": expected " + std::to_string(columns) + " columns, got " + std::to_string(cells.size()));
    std::vector<double> v;
    for (const auto& c : cells) {
      try {
        size_t used = 0;
        const double d = std::stod(c, &used);
        if (used != c.size()) throw std::invalid_argument(c);
        if (!std::isfinite(d)) throw PathFileError(where + ": value '" + c + "' is not finite");
        v.push_back(d);
      } catch (const PathFileError&) {
        throw;
      } catch (const std::exception&) {
        throw PathFileError(where + ": '" + c + "' is not a number");
      }
    }
    const size_t o = has_time ? 1 : 0;
    if (has_time) {
      if (v[0] < 0.0) throw PathFileError(where + ": t must be >= 0");
      if (!out.times_s.empty() && v[0] <= out.times_s.back()) throw PathFileError(where + ": t must increase strictly");
      out.times_s.push_back(v[0]);
    }
    out.poses.push_back({v[o], v[o + 1], v[o + 2], wrapAngle(v[o + 3])});
    if (has_pitch) {
      if (std::abs(v[o + 4]) > M_PI / 2 + 1e-9) throw PathFileError(where + ": pitch must be in [-pi/2, pi/2] rad");
      out.camera_pitches.push_back(v[o + 4]);
    }
  }
  out.timed = has_time;
  if (out.poses.empty()) throw PathFileError(name + ": no waypoints");
  return out;
}

PathFile loadPathCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw PathFileError(path + ": cannot open path file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parsePathCsv(buf.str(), path);
}

namespace {

// The replay command line; its defaults come from the simulator's config (the mission's camera,
// vehicle and coverage metric), so a path is scored as a mission would be.
struct ReplayCommandLine {
  CLI::App app{"swap_sim offline modes: fly a path file through a world and score its coverage, or describe a "
               "world (camera, vehicle and coverage parameters from the swap_sim config; options override them)",
               "swap_sim"};
  std::string config;
  ReplayOptions o;
  double camera_rate_hz = 0, max_speed_mps = 0;
  int image_width_px = 0, image_height_px = 0;
  std::string gimbal;

  ReplayCommandLine() {
    app.add_option("--config", config, "swap_sim config (default: $SWAP_SIM_CONFIG, /etc/swap/sim.yaml, the data dir)");
    app.add_option("--world", o.world_path, "world file (services/sim/WORLD_FORMAT.md)")->required();
    app.add_option("--path", o.path_csv,
                   "CSV of waypoints x,y,z,yaw or a timed trajectory t,x,y,z,yaw (rad); with a header, a last "
                   "column pitch aims the camera gimbal");
    app.add_option("--out", o.out_dir, "output directory for metrics.csv and summary.json (created)");
    app.add_flag("--describe", o.describe, "print the world's semantics, areas and reachable coverage as JSON");
    app.add_option("--camera-rate", camera_rate_hz, "[Hz] camera frames per second")->check(swap::core::positiveNumber());
    app.add_option("--seed", o.seed, "random seed (replay itself has no noise)")->check(swap::core::nonNegativeNumber());
    app.add_option("--dt", o.dt_s, "[s] simulation step")->check(CLI::Range(1e-6, 1.0))->capture_default_str();
    app.add_option("--max-time", o.max_time_s, "[s] stop after this much simulated time")
        ->check(swap::core::positiveNumber())
        ->capture_default_str();
    app.add_option("--max-speed", max_speed_mps, "[m/s] vehicle speed limit")->check(swap::core::positiveNumber());
    app.add_option("--image-width", image_width_px, "[px] camera image width")->check(CLI::Range(1, 100000));
    app.add_option("--image-height", image_height_px, "[px] camera image height")->check(CLI::Range(1, 100000));
    app.add_option("--gimbal", gimbal, "MIN:MAX camera pitch range in degrees (0:0 = a level camera)");
  }
};

}  // namespace

std::string replayUsage() { return ReplayCommandLine().app.help(); }

ReplayOptions parseReplayArgs(const std::vector<std::string>& args, bool* help) {
  ReplayCommandLine cli;
  if (help) *help = false;
  try {
    core::parseArguments(cli.app, args);
  } catch (const CLI::CallForHelp&) {
    if (help) *help = true;
    return cli.o;
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  ReplayOptions o = cli.o;
  const auto config = core::Config::fromFile(core::resolveConfigPath(
      "swap_sim", cli.config.empty() ? std::nullopt : std::optional<std::filesystem::path>(cli.config)));
  const auto params = SimulatorParams::fromConfig(config);
  o.camera = params.camera;
  o.vehicle = params.vehicle;
  o.coverage = params.coverage;
  if (!cli.app.count("--seed")) o.seed = params.lidar.seed;
  if (cli.camera_rate_hz > 0) o.camera.rate_hz = cli.camera_rate_hz;
  if (cli.max_speed_mps > 0) o.vehicle.max_speed_mps = cli.max_speed_mps;
  if (cli.image_width_px > 0) o.camera.image_width_px = cli.image_width_px;
  if (cli.image_height_px > 0) o.camera.image_height_px = cli.image_height_px;
  if (!cli.gimbal.empty()) {
    double lo = 0, hi = 0;
    char colon = 0;
    std::istringstream in(cli.gimbal);
    if (!(in >> lo >> colon >> hi) || colon != ':' || !in.eof() || lo < -90 || lo > 0 || hi < 0 || hi > 90)
      throw UsageError("--gimbal: must be MIN:MAX in degrees with -90 <= MIN <= 0 <= MAX <= 90 (got '" + cli.gimbal + "')");
    o.vehicle.gimbal_min_pitch_deg = lo;
    o.vehicle.gimbal_max_pitch_deg = hi;
  }
  if (o.describe) return o;
  if (o.path_csv.empty()) throw UsageError("--path is required");
  if (o.out_dir.empty()) throw UsageError("--out is required");
  return o;
}

ReplayResult runReplay(const ReplayOptions& options) {
  const PathFile path = loadPathCsv(options.path_csv);
  SimulatorParams params;
  params.camera = options.camera;
  params.coverage = options.coverage;
  params.vehicle = options.vehicle;
  params.lidar.seed = options.seed;
  Simulator sim(loadWorld(options.world_path), params);
  const double t0 = path.timed ? path.times_s.front() : 0.0;
  if (path.timed) sim.resetVehicle(path.poses.front(), t0);
  else sim.vehicle().setPath(path.poses, 1, path.camera_pitches);

  // Output directory first, so a bad --out fails before the flight rather than after.
  std::filesystem::create_directories(options.out_dir);
  const double frame_period = 1.0 / options.camera.rate_hz;
  sim.takeCameraFrame();
  uint64_t frames_taken = 1;
  double last_frame_t = t0;
  bool completed = false;
  const auto max_steps = static_cast<uint64_t>(std::ceil(options.max_time_s / options.dt_s));
  double t = t0;
  for (uint64_t k = 1; k <= max_steps; ++k) {
    // Time from the step count, not a running sum, so long runs do not drift.
    t = t0 + static_cast<double>(k) * options.dt_s;
    if (path.timed) {
      const auto [pose, pitch] = interpolate(path, std::min(t, path.times_s.back()));
      sim.vehicle().teleport(pose, t, pitch);
    } else {
      sim.step(options.dt_s);
    }
    if (t - t0 >= static_cast<double>(frames_taken) * frame_period - 1e-9) {
      sim.takeCameraFrame();
      ++frames_taken;
      last_frame_t = t;
    }
    completed = path.timed ? t >= path.times_s.back() : sim.vehicle().state().arrived;
    if (completed) break;
  }
  if (last_frame_t != t) sim.takeCameraFrame();  // the final pose always gets a frame

  RunSummary r;
  r.world = options.world_path;
  r.path = options.path_csv;
  r.mode = path.timed ? "trajectory" : "waypoints";
  r.completed = completed;
  r.duration_s = t - t0;
  r.distance_m = sim.vehicle().state().distance_flown_m;
  r.collisions = sim.vehicle().state().collisions;
  r.start_in_collision = sim.startInCollision();
  r.coverage_fraction = sim.coverage().coveredFraction();
  r.camera_frames = sim.cameraFrames();
  r.camera_rate_hz = options.camera.rate_hz;
  r.l_max_m = sim.camera().lMax();
  r.seed = options.seed;
  r.semantics = sim.world().semantics();
  r.per_semantic = sim.coverage().perSemantic();
  const std::filesystem::path out(options.out_dir);
  sim.metrics().writeCsv((out / "metrics.csv").string());
  writeSummaryJson(r, (out / "summary.json").string());
  return r;
}

int replayMain(const std::vector<std::string>& args) {
  ReplayOptions options;
  try {
    bool help = false;
    options = parseReplayArgs(args, &help);
    if (help) {
      std::cout << replayUsage();
      return 0;
    }
  } catch (const UsageError& e) {
    std::cerr << "swap_sim: " << e.what() << "\n(run 'swap_sim --help' for usage)\n";
    return 2;
  } catch (const core::ConfigError& e) {
    std::cerr << "swap_sim: config error: " << e.what() << "\n";
    return 2;
  }
  try {
    if (options.describe) {
      SimulatorParams params;
      params.camera = options.camera;
      params.vehicle = options.vehicle;
      params.coverage = options.coverage;
      const Simulator sim(loadWorld(options.world_path), params);
      ReachabilityParams reach;
      reach.standoff_m = std::min(reach.standoff_m, 0.7 * sim.camera().lMax());
      std::cout << worldReportJson(checkWorld(sim, reach));
      return 0;
    }
    const ReplayResult r = runReplay(options);
    std::cerr << "swap_sim: " << (r.completed ? "completed" : "stopped at --max-time") << " in " << r.duration_s
              << " s, coverage " << 100.0 * r.coverage_fraction << " %, distance " << r.distance_m << " m, "
              << r.collisions << " collisions; wrote " << options.out_dir << "\n";
    return 0;
  } catch (const WorldError& e) {
    std::cerr << "swap_sim: " << e.what() << "\n";
    return 2;
  } catch (const PathFileError& e) {
    std::cerr << "swap_sim: " << e.what() << "\n";
    return 2;
  } catch (const MeshFileError& e) {
    std::cerr << "swap_sim: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "swap_sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "swap_sim: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace swap::sim
