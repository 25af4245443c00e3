#include "supervisor/flown_path.hpp"

#include <algorithm>
#include <cmath>

namespace swap::supervisor {
namespace {
double gap(const FlownPose& a, const FlownPose& b) { return std::hypot(std::hypot(a.x - b.x, a.y - b.y), a.z - b.z); }
}  // namespace

bool FlownPath::add(const FlownPose& pose) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.z)) return false;
  if (!flown_.empty() && gap(flown_.back(), pose) <= kSpacingM) return false;
  flown_.push_back(pose);
  const auto loop =
      std::find_if(retrace_.begin(), retrace_.end(), [&](const FlownPose& p) { return gap(p, pose) < kSpacingM; });
  if (loop != retrace_.end())
    retrace_.erase(loop + 1, retrace_.end());
  else
    retrace_.push_back(pose);
  return true;
}

double FlownPath::retraceLength() const {
  double length = 0;
  for (std::size_t i = 1; i < retrace_.size(); ++i) length += gap(retrace_[i], retrace_[i - 1]);
  return length;
}

void FlownPath::assign(std::vector<FlownPose> flown, std::vector<FlownPose> loop_free) {
  flown_ = std::move(flown);
  retrace_ = std::move(loop_free);
}

}  // namespace swap::supervisor
