#include "supervisor/timeline.hpp"

namespace swap::supervisor {

bool Timeline::record(double now_s, Mode mode, SemanticId semantic, const std::string& reason,
                      std::size_t max_entries) {
  if (!entries_.empty() && entries_.back().mode == mode && entries_.back().semantic == semantic) return false;
  if (entries_.empty() && mode == Mode::kIdle) return false;
  entries_.push_back(ModeChange{now_s, mode, semantic, reason});
  if (entries_.size() <= max_entries) return false;
  entries_.erase(entries_.begin());
  return true;
}

}  // namespace swap::supervisor
