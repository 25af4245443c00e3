#pragma once
// The plan requests whose results the simulated clock waits for (lockstep with the planner).
// Requests and results travel on different topics from different writers, so a quick result can
// arrive before its request: it is remembered, and that request is then never waited for.

#include <cstddef>
#include <cstdint>
#include <set>

namespace swap::sim {

class OpenRequests {
 public:
  /// A request was seen: wait for its result, unless that came first.
  void requested(std::uint64_t id) {
    if (early_.erase(id) == 0) open_.insert(id);
  }
  /// A result was seen.
  void answered(std::uint64_t id) {
    if (open_.erase(id) > 0) return;
    early_.insert(id);
    // Results of requests never seen here (sent before a restart, or by others) are bounded:
    // the lowest id goes first, the oldest of the supervisor's (its ids increase).
    if (early_.size() > kMaxEarly) early_.erase(early_.begin());
  }
  bool empty() const { return open_.empty(); }
  std::size_t size() const { return open_.size(); }
  /// Stop waiting for the open requests (timed out, or no planner to answer).
  void clear() { open_.clear(); }

 private:
  static constexpr std::size_t kMaxEarly = 256;
  std::set<std::uint64_t> open_;
  std::set<std::uint64_t> early_;  ///< results whose request has not arrived (yet)
};

}  // namespace swap::sim
