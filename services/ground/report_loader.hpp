#pragma once
// Replay: a finished mission's report directory (tools/demo.py, `swapctl export`) turned into the
// messages the live view is fed, so the page is the same in both modes.
//
//   mission.json   mode, semantics (swapctl export)     -> MissionStatus
//   coverage.csv   mesh coverage, explored volume         -> MissionStatus.history / coverage series
//   path.csv       flown path (the robot at its end)      -> MissionStatus.flown_path, VehicleState
//   timeline.csv   mode changes                           -> MissionStatus.timeline
//   metrics.csv    ground-truth coverage (demo, or sim/)  -> EvalMetrics
//   meshes/semantic_<id>.ply (inspected, best_distance)   -> SemanticMesh
//   map.bt         OctoMap                                -> MapSnapshot
//
// Every file is optional; what is there is shown. A file that is there but malformed is named in
// the returned problems and skipped.

#include <filesystem>
#include <string>
#include <vector>

#include "ground/mission_view.hpp"

namespace swap::ground {

struct ReportLoad {
  std::vector<std::string> loaded;    ///< files taken up
  std::vector<std::string> problems;  ///< "<file>: <why>" for files skipped
};

/// Feeds `view` from a report directory. Throws std::runtime_error when `dir` is not a directory.
ReportLoad loadReport(const std::filesystem::path& dir, MissionView& view);

}  // namespace swap::ground
