#pragma once
// Replay of an MCAP recording (`swapctl record`): its samples, in the order they were recorded,
// fed to the live view's handlers, each held to the checks a Reader applies. The page then shows
// the mission as it was when the recording ended. Heartbeats are left out: a replay has no live
// services.

#include <cstdint>
#include <filesystem>
#include <string>

#include "ground/mission_view.hpp"

namespace swap::ground {

struct RecordingLoad {
  uint64_t fed = 0, refused = 0, skipped = 0;
  std::string first_refusal;  ///< why the first refused sample was
  std::string truncated;      ///< the file is cut off there ("" if whole)
  std::string stopped;        ///< a corruption stopped the replay there ("" if none)
};

/// Feeds `view` from `file`; mcap::Error if it is not an MCAP file.
RecordingLoad loadRecording(const std::filesystem::path& file, MissionView& view);

}  // namespace swap::ground
