#pragma once
// The mission's mode changes, oldest first, each with the reason that caused it: for the status,
// the report's timeline.csv and the logs. A change is recorded only when the mode or the active
// semantic differs from the last recorded one; the oldest entries go beyond a bound.

#include <cstddef>
#include <string>
#include <vector>

#include "supervisor/mission_types.hpp"

namespace swap::supervisor {

class Timeline {
 public:
  /// Records `mode` (with `semantic`) unless it is the last recorded; true when an old entry was
  /// dropped to keep at most `max_entries`. An idle mission records nothing until it starts.
  bool record(double now_s, Mode mode, SemanticId semantic, const std::string& reason, std::size_t max_entries);

  const std::vector<ModeChange>& entries() const { return entries_; }
  /// Takes up a saved timeline (restore): later records continue from its last entry.
  void assign(std::vector<ModeChange> entries) { entries_ = std::move(entries); }

 private:
  std::vector<ModeChange> entries_;
};

}  // namespace swap::supervisor
