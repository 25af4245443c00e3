#include "ground/report_loader.hpp"

#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/mesh_file.hpp"
#include "io/ply.hpp"
#include "swap_msgs/enum_names.hpp"

namespace swap::ground {
namespace {

namespace fs = std::filesystem;
using Rows = std::vector<std::map<std::string, std::string>>;

// A small CSV reader for the report's own files (header line, comma separated, quoted fields).
Rows readCsv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot open");
  auto split = [](const std::string& line) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '"') {
        if (quoted && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
        else quoted = !quoted;
      } else if (c == ',' && !quoted) {
        out.emplace_back();
      } else if (c != '\r') {
        out.back() += c;
      }
    }
    return out;
  };
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("empty");
  const auto header = split(line);
  Rows rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto fields = split(line);
    if (fields.size() != header.size())
      throw std::runtime_error("line " + std::to_string(rows.size() + 2) + " has " + std::to_string(fields.size()) +
                               " fields, the header " + std::to_string(header.size()));
    auto& row = rows.emplace_back();
    for (size_t i = 0; i < header.size(); ++i) row[header[i]] = fields[i];
  }
  return rows;
}

double number(const std::map<std::string, std::string>& row, const std::string& column) {
  const auto it = row.find(column);
  if (it == row.end()) throw std::runtime_error("no column '" + column + "'");
  size_t used = 0;
  const double v = std::stod(it->second, &used);
  if (used != it->second.size() || !std::isfinite(v)) throw std::runtime_error("'" + it->second + "' is not a number");
  return v;
}

msgs::mission::MissionMode modeOf(const std::string& name) {
  if (const auto mode = msgs::parseMissionMode(name)) return *mode;
  throw std::runtime_error("unknown mode '" + name + "'");
}

msgs::mission::SemanticPhase phaseOf(const std::string& name) {
  if (const auto phase = msgs::parseSemanticPhase(name)) return *phase;
  throw std::runtime_error("unknown phase '" + name + "'");
}

msgs::semantic::SemanticMesh meshFromPly(const fs::path& file, uint16_t id) {
  const auto mesh = io::readMeshFile(file.string());  // range-checked indices, finite vertices
  msgs::semantic::SemanticMesh m;
  m.semantic_id(id);
  m.revision(1);
  for (const auto& v : mesh.vertices) {
    msgs::common::Vec3 p;
    p.x(v.x());
    p.y(v.y());
    p.z(v.z());
    m.vertices().push_back(p);
  }
  for (const auto& t : mesh.triangles) {
    msgs::semantic::Face f;
    f.v0(t[0]);
    f.v1(t[1]);
    f.v2(t[2]);
    m.faces().push_back(f);
  }
  // Per-face attributes of meshing's export (ply_io.hpp): inspected (uchar), best_distance (-1 none).
  const auto ply = io::readPly(file.string());
  const auto* faces = ply.element("face");
  const auto* inspected = faces ? faces->scalar("inspected") : nullptr;
  const auto* distance = faces ? faces->scalar("best_distance") : nullptr;
  double total = 0, seen = 0;
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    // Fan triangulation of polygons would shift the rows; only a pure triangle file maps 1:1.
    const bool rows_match = faces && faces->count == mesh.triangles.size();
    const bool is_inspected = rows_match && inspected && (*inspected)[f] != 0;
    const double d = rows_match && distance ? (*distance)[f] : -1;
    m.face_inspected().push_back(is_inspected);
    m.face_best_distance().push_back(d >= 0 ? static_cast<float>(d) : INFINITY);
    const auto& t = mesh.triangles[f];
    const double area =
        0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
    total += area;
    if (is_inspected) seen += area;
  }
  m.total_area(total);
  m.inspected_area(seen);
  return m;
}

// Runs `load` when `file` exists: the file is listed as loaded, or as a problem with what it threw.
template <typename Load>
void attempt(ReportLoad& result, const fs::path& file, const Load& load) {
  if (!fs::exists(file)) return;
  try {
    load();
    result.loaded.push_back(file.string());
  } catch (const std::exception& e) {
    result.problems.push_back(file.string() + ": " + e.what());
  }
}

msgs::mission::SemanticState semanticFromJson(const nlohmann::json& s) {
  msgs::mission::SemanticState sem;
  sem.semantic_id(s.at("id").get<uint16_t>());
  sem.phase(phaseOf(s.at("phase").get<std::string>()));
  sem.coverage(s.value("mesh_coverage", 0.0));
  sem.holes(s.value("holes", 0u));
  sem.time_spent(s.value("time_spent_s", 0.0));
  sem.unreachable_faces(s.value("unreachable_faces", 0u));
  sem.sweeps(s.value("residual_sweeps", 0u));
  sem.tours(s.value("tours", 0u));
  sem.negative_gain_tours(s.value("negative_gain_tours", 0u));
  sem.note(s.value("note", std::string()));
  return sem;
}

// mission.json, as swapctl export writes it.
void readMissionJson(const fs::path& file, msgs::mission::MissionStatus& status) {
  std::ifstream in(file);
  const auto j = nlohmann::json::parse(in);
  status.mode(modeOf(j.at("mode").get<std::string>()));
  status.mission_time(j.value("mission_time_s", 0.0));
  status.distance_flown(j.value("distance_flown_m", 0.0));
  status.explored_volume(j.value("explored_volume_m3", 0.0));
  status.semantic_coverage(j.value("mesh_coverage", 0.0));
  status.planner_compute_time(j.value("planner_compute_time_s", 0.0));
  status.end_reason(j.value("end_reason", std::string()));
  for (const auto& s : j.value("semantics", nlohmann::json::array())) status.semantics().push_back(semanticFromJson(s));
}

// summary.json (the simulator's run summary): the budget, and the final mode when mission.json gave none.
void readSummaryJson(const fs::path& dir, bool have_status, msgs::mission::MissionStatus& status) {
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  if (j.contains("duration_s") && j["duration_s"].is_number()) status.time_budget(j["duration_s"].get<double>());
  if (!have_status && j.contains("final_mode") && j["final_mode"].is_string())
    status.mode(modeOf(j["final_mode"].get<std::string>()));
  status.detail("replay of " + dir.filename().string());
}

void readTimeline(const fs::path& file, msgs::mission::MissionStatus& status) {
  for (const auto& row : readCsv(file)) {
    msgs::mission::ModeChange c;
    c.time_ns(static_cast<uint64_t>(std::max(0.0, number(row, "mission_time_s")) * 1e9));
    c.mode(modeOf(row.at("mode")));
    c.semantic_id(static_cast<uint16_t>(number(row, "semantic")));
    c.reason(row.at("reason"));
    status.timeline().push_back(c);
  }
}

void readFlownPath(const fs::path& file, msgs::mission::MissionStatus& status) {
  for (const auto& row : readCsv(file)) {
    msgs::vehicle::Waypoint w;
    w.x(number(row, "x"));
    w.y(number(row, "y"));
    w.z(number(row, "z"));
    w.yaw(number(row, "yaw"));
    if (row.count("pitch")) w.camera_pitch(number(row, "pitch"));  // path.csv before it had pitch
    status.flown_path().push_back(w);
  }
}

void readCoverageHistory(const fs::path& file, std::vector<msgs::mission::ProgressSample>& history) {
  for (const auto& row : readCsv(file)) {
    msgs::mission::ProgressSample p;
    p.mission_time(number(row, "mission_time_s"));
    p.semantic_coverage(number(row, "semantic_coverage_percent") / 100);
    p.explored_volume(number(row, "explored_volume_m3"));
    history.push_back(p);
  }
}

// The robot where the flown path ends.
msgs::vehicle::VehicleState vehicleAt(const msgs::vehicle::Waypoint& w) {
  msgs::vehicle::VehicleState v;
  v.pose().position().x(w.x());
  v.pose().position().y(w.y());
  v.pose().position().z(w.z());
  v.pose().orientation().w(std::cos(w.yaw() / 2));
  v.pose().orientation().z(std::sin(w.yaw() / 2));
  v.yaw(w.yaw());
  return v;
}

// The coverage series of the live view are built from successive statuses: replay the history
// as such, then the final status, and the robot at the end of its path.
void replayStatus(const std::vector<msgs::mission::ProgressSample>& history, msgs::mission::MissionStatus& status,
                  MissionView& view) {
  for (const auto& p : history) {
    msgs::mission::MissionStatus s;
    s.mission_time(p.mission_time());
    s.semantic_coverage(p.semantic_coverage());
    view.onStatus(s);
  }
  status.history(history);
  if (status.mission_time() == 0 && !history.empty()) status.mission_time(history.back().mission_time());
  view.onStatus(status);
  if (!status.flown_path().empty()) view.onVehicle(vehicleAt(status.flown_path().back()));
}

// metrics.csv of the report, else of its sim/ directory.
void loadMetrics(const fs::path& dir, MissionView& view, ReportLoad& result) {
  for (const auto& metrics_file : {dir / "metrics.csv", dir / "sim" / "metrics.csv"}) {
    if (!fs::exists(metrics_file)) continue;
    attempt(result, metrics_file, [&] {
      for (const auto& row : readCsv(metrics_file)) {
        msgs::eval::EvalMetrics m;
        m.mission_time(number(row, "t"));
        m.coverage(number(row, "coverage_percent") / 100);
        m.distance_flown(number(row, "distance_m"));
        view.onMetrics(m);
      }
    });
    break;
  }
}

void loadMeshes(const fs::path& dir, MissionView& view, ReportLoad& result) {
  if (!fs::is_directory(dir / "meshes")) return;
  for (const auto& entry : fs::directory_iterator(dir / "meshes")) {
    const auto name = entry.path().filename().string();
    unsigned id = 0;
    char tail = 0;
    // semantic_<id>.ply, as swapctl export names them
    if (std::sscanf(name.c_str(), "semantic_%u.pl%c", &id, &tail) != 2 || tail != 'y' || id == 0 || id > 65535)
      continue;
    attempt(result, entry.path(), [&] {
      const auto why = view.onMesh(meshFromPly(entry.path(), static_cast<uint16_t>(id)));
      if (!why.empty()) throw std::runtime_error(why);
    });
  }
}

msgs::mapping::MapSnapshot snapshotFromOctomap(const fs::path& file) {
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(file.string())) throw std::runtime_error("not an OctoMap binary file");
  msgs::mapping::MapSnapshot snapshot;
  snapshot.header().frame_id("world");
  snapshot.seq(1);
  snapshot.resolution(tree.getResolution());
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  snapshot.bounds_min().x(x0), snapshot.bounds_min().y(y0), snapshot.bounds_min().z(z0);
  snapshot.bounds_max().x(x1), snapshot.bounds_max().y(y1), snapshot.bounds_max().z(z1);
  snapshot.octree(map::serializeTree(tree));
  return snapshot;
}

}  // namespace

ReportLoad loadReport(const fs::path& dir, MissionView& view) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": not a directory");
  ReportLoad result;
  view.setSource("replay", dir.string());

  msgs::mission::MissionStatus status;
  status.header().frame_id("world");
  status.mode(msgs::mission::MODE_DONE);
  bool have_status = false;
  attempt(result, dir / "mission.json", [&] {
    readMissionJson(dir / "mission.json", status);
    have_status = true;
  });
  attempt(result, dir / "summary.json", [&] { readSummaryJson(dir, have_status, status); });
  attempt(result, dir / "timeline.csv", [&] { readTimeline(dir / "timeline.csv", status); });
  attempt(result, dir / "path.csv", [&] { readFlownPath(dir / "path.csv", status); });
  std::vector<msgs::mission::ProgressSample> history;
  attempt(result, dir / "coverage.csv", [&] { readCoverageHistory(dir / "coverage.csv", history); });
  replayStatus(history, status, view);
  loadMetrics(dir, view, result);
  loadMeshes(dir, view, result);
  attempt(result, dir / "map.bt", [&] {
    if (const auto why = view.onMapSnapshot(snapshotFromOctomap(dir / "map.bt")); !why.empty())
      throw std::runtime_error(why);
  });
  return result;
}

}  // namespace swap::ground
