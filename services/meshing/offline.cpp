#include "meshing/offline.hpp"

#include "core/cli.hpp"
#include <nlohmann/json.hpp>

#include "io/cloud_file.hpp"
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

nlohmann::json vector(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::string OfflineOptions::reportPath() const {
  std::string base = out_path;
  if (io::lowerExtension(base) == "ply") base.resize(base.size() - 4);
  return base + ".holes.json";
}

namespace {

// The offline command line; MeshingParams defaults are the service's.
struct OfflineCommandLine {
  CLI::App app{"swap_meshing offline mode: reconstructs the points of one label (all points without --label) of a "
               "cloud file with Advancing Front Surface Reconstruction and writes MESH.ply plus the hole report "
               "MESH.holes.json. Exit codes: 0 mesh written, 1 no mesh (degenerate cloud; report written), 2 bad "
               "arguments or input",
               "swap_meshing"};
  OfflineOptions o;
  std::int64_t label = 0;
  std::size_t min_hole_edges = 0;

  OfflineCommandLine() {
    app.add_option("--cloud", o.cloud_path, "input cloud: .ply, .pcd or .xyz/.pwn (x y z [nx ny nz | r g b] [label], or a header naming the columns)")->required();
    app.add_option("--out", o.out_path, "output mesh (.ply)")->required();
    app.add_option("--label", label, "semantic label to mesh (default: all points)");
    app.add_option("--label-field", o.label_field, "name of the label field in PLY and PCD files")->capture_default_str();
    app.add_option("--leaf", o.meshing.leaf_m,
                   "[m] subsampling voxel; the reconstruction follows the subsampled cloud's spacing")
        ->check(swap::core::positiveNumber())
        ->capture_default_str();
    app.add_option("--min-hole-perimeter", o.meshing.holes.min_perimeter_m,
                   "[m] gaps with a shorter boundary are not reported as holes")
        ->check(swap::core::nonNegativeNumber())
        ->capture_default_str();
    app.add_option("--min-hole-edges", min_hole_edges, "gaps with fewer boundary edges are not reported as holes")
        ->check(swap::core::nonNegativeNumber())
        ->capture_default_str();
    app.add_flag("--ascii", o.ascii, "write an ascii PLY instead of binary");
  }
};

}  // namespace

std::string offlineUsage() { return OfflineCommandLine().app.help(); }

bool isOfflineInvocation(const std::vector<std::string>& args) {
  return std::find(args.begin(), args.end(), "--cloud") != args.end();
}

OfflineOptions parseOfflineArgs(const std::vector<std::string>& args) {
  OfflineCommandLine cli;
  cli.min_hole_edges = cli.o.meshing.holes.min_edges;
  try {
    core::parseArguments(cli.app, args);
  } catch (const CLI::ParseError& e) {
    throw UsageError(e.what());
  }
  OfflineOptions o = cli.o;
  if (cli.app.count("--label")) o.label = cli.label;
  o.meshing.holes.min_edges = cli.min_hole_edges;
  try {
    validate(o.meshing);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return o;
}

void writeHoleReport(std::ostream& out, const MeshBuild& build, const std::string& source) {
  const BoundaryAnalysis& boundary = build.boundary;
  nlohmann::ordered_json edges = nlohmann::ordered_json::array();
  for (const BoundaryEdge& e : boundary.boundary_edges) edges.push_back({{"v0", e.v0}, {"v1", e.v1}, {"face", e.face}});
  nlohmann::ordered_json holes = nlohmann::ordered_json::array();
  for (const Hole& hole : boundary.holes)
    holes.push_back({{"edge_count", hole.edgeCount()},
                     {"perimeter_m", hole.perimeter_m},
                     {"centroid", vector(hole.centroid)},
                     {"closed_loop", hole.closed_loop},
                     {"edges", hole.edges},
                     {"faces", hole.faces}});
  const nlohmann::ordered_json report = {{"source", source},
                                         {"status", toString(build.status)},
                                         {"diagnostic", build.diagnostic},
                                         {"input_points", build.input_points},
                                         {"subsampled_points", build.subsampled_points},
                                         {"point_spacing_m", build.point_spacing_m},
                                         {"edge_bound_m", build.edge_bound_m},
                                         {"vertices", build.mesh.vertices.size()},
                                         {"faces", build.mesh.faces.size()},
                                         {"surface_area_m2", build.mesh.surfaceArea()},
                                         {"closed", boundary.closed()},
                                         {"non_manifold_edges", boundary.non_manifold_edges},
                                         {"ignored_gaps", boundary.ignored_gaps},
                                         {"ignored_gap_edges", boundary.ignored_gap_edges},
                                         {"boundary_edge_count", boundary.boundary_edges.size()},
                                         {"boundary_edges", edges},
                                         {"holes", holes}};
  out << report.dump(2) << "\n";
}

int runOffline(const OfflineOptions& options, std::ostream& log) {
  io::LabelledCloud input;
  try {
    input = io::readCloudFile(options.cloud_path, options.label_field);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
  std::size_t dropped = 0;
  std::vector<std::size_t> selected;
  try {
    selected = io::selectIndices(input, options.label, &dropped);
  } catch (const std::exception& e) {
    throw UsageError(options.cloud_path + ": " + e.what() + " (a label field named '" + options.label_field +
                     "'; --label-field names another)");
  }
  OrientedCloud cloud;
  for (const std::size_t i : selected) cloud.points.push_back(input.points[i]);
  const auto& points = cloud.points;
  if (points.empty()) {
    throw UsageError(options.cloud_path + ": no " + (options.label ? "points with label " + std::to_string(*options.label)
                                                                   : std::string("points")));
  }
  log << "swap_meshing: " << points.size() << " points from " << options.cloud_path;
  if (dropped > 0) log << " (" << dropped << " non-finite dropped)";
  // No sensor origins offline: the file's normals orient the surface where it has them (every
  // selected one finite and non-zero), else the orientation falls back to geometry.
  if (input.hasNormals() &&
      std::all_of(selected.begin(), selected.end(),
                  [&](std::size_t i) { return input.normals[i].allFinite() && input.normals[i].norm() > 1e-6f; })) {
    for (const std::size_t i : selected) cloud.view_dirs.push_back(input.normals[i].normalized());
    log << " (oriented by the file's normals)";
  }
  log << '\n';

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
