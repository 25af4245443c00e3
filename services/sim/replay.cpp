#include "sim/replay.hpp"

#include "sim/mesh_io.hpp"
#include "sim/ray_caster.hpp"
#include "sim/world.hpp"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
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

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

double parseNumberArg(const std::string& flag, const std::string& value) {
  try {
    size_t used = 0;
    const double v = std::stod(value, &used);
    if (used != value.size() || !std::isfinite(v)) throw std::invalid_argument(value);
    return v;
  } catch (const std::exception&) {
    throw UsageError(flag + ": '" + value + "' is not a finite number");
  }
}

double positiveArg(const std::string& flag, const std::string& value) {
  const double v = parseNumberArg(flag, value);
  if (!(v > 0.0)) throw UsageError(flag + ": must be > 0 (got " + value + ")");
  return v;
}

// Pose on a timed trajectory at time t (linear position, shortest-arc yaw).
Pose4 interpolate(const PathFile& path, double t) {
  const auto& ts = path.times_s;
  if (t <= ts.front()) return path.poses.front();
  if (t >= ts.back()) return path.poses.back();
  const size_t i = static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  const double f = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
  const Pose4& a = path.poses[i - 1];
  const Pose4& b = path.poses[i];
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.z + f * (b.z - a.z), wrapAngle(a.yaw + f * wrapAngle(b.yaw - a.yaw))};
}

}  // namespace

PathFile parsePathCsv(const std::string& text, const std::string& name) {
  PathFile out;
  std::istringstream in(text);
  std::string line;
  size_t line_no = 0;
  int columns = 0;  // 4 or 5 once known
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
      if (joined == "t,x,y,z,yaw") columns = 5;
      else if (joined == "x,y,z,yaw") columns = 4;
      else throw PathFileError(where + ": header must be 't,x,y,z,yaw' or 'x,y,z,yaw' (got '" + joined + "')");
      continue;
    }
    if (columns == 0) {
      if (cells.size() != 4 && cells.size() != 5)
        throw PathFileError(where + ": expected 4 (x,y,z,yaw) or 5 (t,x,y,z,yaw) columns, got " + std::to_string(cells.size()));
      columns = static_cast<int>(cells.size());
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
    const size_t o = columns == 5 ? 1 : 0;
    if (columns == 5) {
      if (v[0] < 0.0) throw PathFileError(where + ": t must be >= 0");
      if (!out.times_s.empty() && v[0] <= out.times_s.back()) throw PathFileError(where + ": t must increase strictly");
      out.times_s.push_back(v[0]);
    }
    out.poses.push_back({v[o], v[o + 1], v[o + 2], wrapAngle(v[o + 3])});
  }
  out.timed = columns == 5;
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

std::string replayUsage() {
  return "usage: swap_sim --world W.yaml --path P.csv --out DIR [options]\n"
         "  --world PATH         world file (services/sim/WORLD_FORMAT.md)\n"
         "  --path PATH          CSV of waypoints x,y,z,yaw or a timed trajectory t,x,y,z,yaw (yaw in rad)\n"
         "  --out DIR            output directory for metrics.csv and summary.json (created)\n"
         "  --camera-rate HZ     camera frames per second (default 5)\n"
         "  --seed S             random seed (default 1; replay itself has no noise)\n"
         "  --dt S               simulation step in seconds (default 0.02)\n"
         "  --max-time S         stop after this much simulated time (default 7200)\n"
         "  --max-speed MPS      vehicle speed limit (default 1.0)\n"
         "  --image-width PX     camera image width (default 1280)\n"
         "  --image-height PX    camera image height (default 960)\n"
         "  --help               this text\n";
}

ReplayOptions parseReplayArgs(const std::vector<std::string>& args, bool* help) {
  ReplayOptions o;
  if (help) *help = false;
  // One table of flags keeps adding options (a DDS mode, say) a one-line change.
  const std::map<std::string, std::function<void(const std::string&, const std::string&)>> flags = {
      {"--world", [&](const std::string&, const std::string& v) { o.world_path = v; }},
      {"--path", [&](const std::string&, const std::string& v) { o.path_csv = v; }},
      {"--out", [&](const std::string&, const std::string& v) { o.out_dir = v; }},
      {"--camera-rate", [&](const std::string& f, const std::string& v) { o.camera.rate_hz = positiveArg(f, v); }},
      {"--seed",
       [&](const std::string& f, const std::string& v) {
         const double s = parseNumberArg(f, v);
         if (s < 0 || s != std::floor(s) || s > 1.8e19) throw UsageError(f + ": must be a non-negative integer");
         o.seed = static_cast<uint64_t>(s);
       }},
      {"--dt", [&](const std::string& f, const std::string& v) { o.dt_s = positiveArg(f, v); }},
      {"--max-time", [&](const std::string& f, const std::string& v) { o.max_time_s = positiveArg(f, v); }},
      {"--max-speed", [&](const std::string& f, const std::string& v) { o.vehicle.max_speed_mps = positiveArg(f, v); }},
      {"--image-width",
       [&](const std::string& f, const std::string& v) { o.camera.image_width_px = static_cast<int>(positiveArg(f, v)); }},
      {"--image-height",
       [&](const std::string& f, const std::string& v) { o.camera.image_height_px = static_cast<int>(positiveArg(f, v)); }},
  };
  for (size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i];
    if (flag == "--help" || flag == "-h") {
      if (help) *help = true;
      return o;
    }
    std::string value;
    bool has_value = false;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
      has_value = true;
    }
    const auto it = flags.find(flag);
    if (it == flags.end()) throw UsageError("unknown argument '" + args[i] + "'");
    if (!has_value) {
      if (i + 1 >= args.size()) throw UsageError(flag + ": missing value");
      value = args[++i];
    }
    it->second(flag, value);
  }
  if (o.world_path.empty()) throw UsageError("--world is required");
  if (o.path_csv.empty()) throw UsageError("--path is required");
  if (o.out_dir.empty()) throw UsageError("--out is required");
  if (o.dt_s > 1.0) throw UsageError("--dt: must be <= 1 s");
  return o;
}

ReplayResult runReplay(const ReplayOptions& options) {
  const World world = loadWorld(options.world_path);
  const PathFile path = loadPathCsv(options.path_csv);
  const CameraModel camera(options.camera);
  const RayCaster caster(world.soup);
  const CollisionChecker checker(caster, options.vehicle.box_size);
  CoverageTracker coverage(world, caster, camera, options.coverage);

  const Pose4 start = path.timed ? path.poses.front() : world.start;
  VehicleModel vehicle(options.vehicle, start, &checker);

  std::filesystem::create_directories(options.out_dir);
  const std::string metrics_path = (std::filesystem::path(options.out_dir) / "metrics.csv").string();
  std::ofstream metrics(metrics_path);
  if (!metrics) throw std::runtime_error(metrics_path + ": cannot write");
  metrics << "t,coverage_percent,distance_m,collisions\n" << std::fixed;

  ReplayResult result;
  result.start_in_collision = vehicle.state().in_collision;
  result.l_max_m = camera.lMax();
  const double t0 = path.timed ? path.times_s.front() : 0.0;
  const double frame_period = 1.0 / options.camera.rate_hz;
  double last_frame_t = -1.0;
  auto frame = [&](double t) {
    coverage.observe(camera.cameraPose(vehicle.state().pose.toIsometry()));
    ++result.camera_frames;
    last_frame_t = t;
    metrics << std::setprecision(3) << t << ',' << std::setprecision(4) << 100.0 * coverage.coveredFraction() << ','
            << std::setprecision(3) << vehicle.state().distance_flown_m << ',' << vehicle.state().collisions << '\n';
  };

  if (!path.timed) vehicle.setPath(path.poses, 1);
  frame(t0);
  uint64_t frames_taken = 1;
  const auto max_steps = static_cast<uint64_t>(std::ceil(options.max_time_s / options.dt_s));
  double t = t0;
  for (uint64_t k = 1; k <= max_steps; ++k) {
    t = t0 + static_cast<double>(k) * options.dt_s;
    if (path.timed) {
      vehicle.teleport(interpolate(path, std::min(t, path.times_s.back())), t);
    } else {
      vehicle.step(options.dt_s);
    }
    if (t - t0 >= static_cast<double>(frames_taken) * frame_period - 1e-9) {
      frame(t);
      ++frames_taken;
    }
    const bool done = path.timed ? t >= path.times_s.back() : vehicle.state().arrived;
    if (done) {
      result.completed = true;
      break;
    }
  }
  if (last_frame_t != t) frame(t);  // the final pose always gets a frame

  result.duration_s = t - t0;
  result.distance_m = vehicle.state().distance_flown_m;
  result.collisions = vehicle.state().collisions;
  result.coverage_fraction = coverage.coveredFraction();
  result.semantics = world.semantics();
  result.per_semantic = coverage.perSemantic();

  const std::string summary_path = (std::filesystem::path(options.out_dir) / "summary.json").string();
  std::ofstream js(summary_path);
  if (!js) throw std::runtime_error(summary_path + ": cannot write");
  js << std::setprecision(6);
  js << "{\n  \"world\": " << jsonString(options.world_path) << ",\n  \"path\": " << jsonString(options.path_csv)
     << ",\n  \"mode\": " << jsonString(path.timed ? "trajectory" : "waypoints")
     << ",\n  \"completed\": " << (result.completed ? "true" : "false") << ",\n  \"duration_s\": " << result.duration_s
     << ",\n  \"distance_m\": " << result.distance_m << ",\n  \"collisions\": " << result.collisions
     << ",\n  \"start_in_collision\": " << (result.start_in_collision ? "true" : "false")
     << ",\n  \"coverage_percent\": " << 100.0 * result.coverage_fraction
     << ",\n  \"camera_frames\": " << result.camera_frames << ",\n  \"camera_rate_hz\": " << options.camera.rate_hz
     << ",\n  \"l_max_m\": " << result.l_max_m << ",\n  \"seed\": " << options.seed << ",\n  \"semantics\": [";
  for (size_t i = 0; i < result.semantics.size(); ++i) {
    const auto& s = result.semantics[i];
    const auto it = result.per_semantic.find(s.id);
    const double frac = it == result.per_semantic.end() ? 0.0 : it->second.fraction();
    js << (i ? "," : "") << "\n    {\"id\": " << s.id << ", \"class\": " << jsonString(s.semantic_class)
       << ", \"object\": " << jsonString(s.object_name) << ", \"area_m2\": " << s.area_m2
       << ", \"coverage_percent\": " << 100.0 * frac << "}";
  }
  js << "\n  ]\n}\n";
  return result;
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
    std::cerr << "swap_sim: " << e.what() << "\n" << replayUsage();
    return 2;
  }
  try {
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
