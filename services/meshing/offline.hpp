// Offline mode of swap_meshing: reconstruct one labelled cloud file into a mesh + hole report.
#pragma once

#include "meshing/semantic_mesher.hpp"

#include <cstdint>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace swap::meshing {

/// Bad command line or input file; main prints what() and exits with kExitUsage.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr int kExitOk = 0;
constexpr int kExitNoMesh = 1;  ///< input fine, but no mesh (degenerate cloud); report still written
constexpr int kExitUsage = 2;

/// Options of `swap_meshing --cloud IN --out MESH.ply [--label L] [--label-field NAME] [--leaf M] ...`.
struct OfflineOptions {
  std::string cloud_path;
  std::string out_path;
  std::optional<std::int64_t> label;
  std::string label_field = "label";
  MeshingParams meshing;
  bool ascii = false;
  /// The hole report path: out_path with ".ply" replaced by ".holes.json".
  std::string reportPath() const;
};

/// Help text of the offline mode.
std::string offlineUsage();

/// True when args (without argv[0]) select the offline mode (contain --cloud).
bool isOfflineInvocation(const std::vector<std::string>& args);

/// Parses the offline options; throws UsageError naming the bad argument.
OfflineOptions parseOfflineArgs(const std::vector<std::string>& args);

/// Runs the offline reconstruction; progress to log. Returns an exit code; throws UsageError for
/// an unreadable / empty input and std::runtime_error when the outputs cannot be written.
int runOffline(const OfflineOptions& options, std::ostream& log);

/// Writes the hole report JSON: status, counts, boundary edges and holes with perimeter/centroid.
void writeHoleReport(std::ostream& out, const MeshBuild& build, const std::string& source);

}  // namespace swap::meshing
