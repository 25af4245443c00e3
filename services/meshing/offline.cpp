#include "meshing/offline.hpp"

#include "meshing/cloud_io.hpp"
#include "meshing/ply_io.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>

namespace swap::meshing {
namespace {

std::string jsonEscape(const std::string& text) {
  std::ostringstream out;
  for (const char c : text) {
    switch (c) {
      case '"': out << "\\\""; break;
      case '\\': out << "\\\\"; break;
      case '\n': out << "\\n"; break;
      case '\t': out << "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int{c} << std::dec;
        } else {
          out << c;
        }
    }
  }
  return out.str();
}

double parseNumber(const std::string& flag, const std::string& value) {
  std::size_t used = 0;
  double number = 0.0;
  try {
    number = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || !std::isfinite(number)) {
    throw UsageError(flag + " expects a number, got '" + value + "'");
  }
  return number;
}

std::int64_t parseInteger(const std::string& flag, const std::string& value) {
  std::size_t used = 0;
  long long number = 0;
  try {
    number = std::stoll(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || value.empty()) throw UsageError(flag + " expects an integer, got '" + value + "'");
  return number;
}

void writeVector(std::ostream& out, const Eigen::Vector3f& v) {
  out << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
}

}  // namespace

std::string OfflineOptions::reportPath() const {
  std::string base = out_path;
  if (base.size() >= 4) {
    std::string tail = base.substr(base.size() - 4);
    std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (tail == ".ply") base.resize(base.size() - 4);
  }
  return base + ".holes.json";
}

std::string offlineUsage() {
  return "usage: swap_meshing --cloud IN.ply|IN.pcd --out MESH.ply [--label L] [--leaf M]\n"
         "                    [--min-hole-perimeter M] [--min-hole-edges N] [--ascii]\n"
         "  Reconstructs the points with label L (all points without --label) with Advancing Front\n"
         "  Surface Reconstruction and writes MESH.ply plus the hole report MESH.holes.json.\n"
         "  --leaf M   subsampling voxel in metres (default 0.2)\n  --min-hole-perimeter M  gaps with a shorter boundary are not reported as holes (default 1.0)\n"
         "  --ascii    write an ascii PLY instead of binary\n"
         "exit codes: 0 mesh written, 1 no mesh (degenerate cloud; report written), 2 bad arguments or input\n";
}

bool isOfflineInvocation(const std::vector<std::string>& args) {
  return std::find(args.begin(), args.end(), "--cloud") != args.end();
}

OfflineOptions parseOfflineArgs(const std::vector<std::string>& args) {
  OfflineOptions options;
  // Flag table: easy to extend, one line per option.
  const std::map<std::string, std::function<void(const std::string&)>> with_value = {
      {"--cloud", [&](const std::string& v) { options.cloud_path = v; }},
      {"--out", [&](const std::string& v) { options.out_path = v; }},
      {"--label", [&](const std::string& v) { options.label = parseInteger("--label", v); }},
      {"--leaf", [&](const std::string& v) { options.meshing.leaf_m = static_cast<float>(parseNumber("--leaf", v)); }},
      {"--min-hole-perimeter",
       [&](const std::string& v) { options.meshing.holes.min_perimeter_m = parseNumber("--min-hole-perimeter", v); }},
      {"--min-hole-edges",
       [&](const std::string& v) {
         const std::int64_t n = parseInteger("--min-hole-edges", v);
         if (n < 0) throw UsageError("--min-hole-edges must be >= 0");
         options.meshing.holes.min_edges = static_cast<std::size_t>(n);
       }},
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--ascii") {
      options.ascii = true;
      continue;
    }
    const auto it = with_value.find(arg);
    if (it == with_value.end()) throw UsageError("unknown argument '" + arg + "'");
    if (i + 1 >= args.size()) throw UsageError(arg + " needs a value");
    it->second(args[++i]);
  }
  if (options.cloud_path.empty()) throw UsageError("--cloud is required");
  if (options.out_path.empty()) throw UsageError("--out is required");
  try {
    validate(options.meshing);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return options;
}

void writeHoleReport(std::ostream& out, const MeshBuild& build, const std::string& source) {
  out << std::setprecision(6);
  const BoundaryAnalysis& boundary = build.boundary;
  out << "{\n"
      << "  \"source\": \"" << jsonEscape(source) << "\",\n"
      << "  \"status\": \"" << toString(build.status) << "\",\n"
      << "  \"diagnostic\": \"" << jsonEscape(build.diagnostic) << "\",\n"
      << "  \"input_points\": " << build.input_points << ",\n"
      << "  \"subsampled_points\": " << build.subsampled_points << ",\n"
      << "  \"vertices\": " << build.mesh.vertices.size() << ",\n"
      << "  \"faces\": " << build.mesh.faces.size() << ",\n"
      << "  \"surface_area_m2\": " << build.mesh.surfaceArea() << ",\n"
      << "  \"closed\": " << (boundary.closed() ? "true" : "false") << ",\n"
      << "  \"non_manifold_edges\": " << boundary.non_manifold_edges << ",\n"
      << "  \"ignored_gaps\": " << boundary.ignored_gaps << ",\n"
      << "  \"ignored_gap_edges\": " << boundary.ignored_gap_edges << ",\n"
      << "  \"boundary_edge_count\": " << boundary.boundary_edges.size() << ",\n"
      << "  \"boundary_edges\": [";
  for (std::size_t i = 0; i < boundary.boundary_edges.size(); ++i) {
    const BoundaryEdge& e = boundary.boundary_edges[i];
    out << (i == 0 ? "" : ", ") << "{\"v0\": " << e.v0 << ", \"v1\": " << e.v1 << ", \"face\": " << e.face << '}';
  }
  out << "],\n  \"holes\": [";
  for (std::size_t h = 0; h < boundary.holes.size(); ++h) {
    const Hole& hole = boundary.holes[h];
    out << (h == 0 ? "\n" : ",\n") << "    {\"edge_count\": " << hole.edgeCount() << ", \"perimeter_m\": " << hole.perimeter_m
        << ", \"centroid\": ";
    writeVector(out, hole.centroid);
    out << ", \"closed_loop\": " << (hole.closed_loop ? "true" : "false") << ", \"edges\": [";
    for (std::size_t i = 0; i < hole.edges.size(); ++i) out << (i == 0 ? "" : ", ") << hole.edges[i];
    out << "], \"faces\": [";
    for (std::size_t i = 0; i < hole.faces.size(); ++i) out << (i == 0 ? "" : ", ") << hole.faces[i];
    out << "]}";
  }
  out << (boundary.holes.empty() ? "]\n" : "\n  ]\n");
  out << "}\n";
}

int runOffline(const OfflineOptions& options, std::ostream& log) {
  LabelledCloud input;
  try {
    input = readLabelledCloud(options.cloud_path);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  std::size_t dropped = 0;
  std::vector<Eigen::Vector3f> points;
  try {
    points = selectPoints(input, options.label, &dropped);
  } catch (const std::exception& e) {
    throw UsageError(options.cloud_path + ": " + e.what());
  }
  if (points.empty()) {
    throw UsageError(options.cloud_path + ": no " + (options.label ? "points with label " + std::to_string(*options.label)
                                                                   : std::string("points")));
  }
  log << "swap_meshing: " << points.size() << " points from " << options.cloud_path;
  if (dropped > 0) log << " (" << dropped << " non-finite dropped)";
  log << '\n';

  OrientedCloud cloud;
  cloud.points = std::move(points);  // no sensor origins offline: orientation falls back to geometry
  const MeshBuild build = buildMesh(cloud, options.meshing);
  log << "swap_meshing: " << toString(build.status) << ", " << build.subsampled_points << " subsampled, "
      << build.mesh.faces.size() << " faces, " << build.boundary.boundary_edges.size() << " boundary edges, "
      << build.boundary.holes.size() << " holes, " << std::fixed << std::setprecision(1) << build.timings.total_ms
      << " ms\n";

  if (build.status == ReconstructionStatus::kOk) {
    writeMeshPly(options.out_path, build.mesh, nullptr, 1.0f,
                 options.ascii ? PlyEncoding::kAscii : PlyEncoding::kBinaryLittleEndian);
  } else {
    log << "swap_meshing: no mesh: " << build.diagnostic << '\n';
  }
  std::ofstream report(options.reportPath());
  if (!report) throw std::runtime_error("cannot write '" + options.reportPath() + "'");
  writeHoleReport(report, build, options.cloud_path);
  if (!report) throw std::runtime_error("error while writing '" + options.reportPath() + "'");
  return build.status == ReconstructionStatus::kOk ? kExitOk : kExitNoMesh;
}

}  // namespace swap::meshing
