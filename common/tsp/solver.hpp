#pragma once

// Symmetric TSP solver: greedy-edge construction, then iterated local search (2-opt, Or-opt and
// Or-3opt moves over K-nearest candidate lists with don't-look bits, segment-local double-bridge
// kicks, accept if not worse). Closed tours and open paths from a fixed start node (solved as a
// tour with an anchoring dummy node). Interchangeable nodes (distance 0, identical rows) are
// merged before the search and visited consecutively. Memory O(n^2), time per kick ~O(K^2).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tsp/distance_matrix.hpp"

namespace swap::tsp {

/// Solver settings. Zero means "automatic" where noted; validate() throws std::invalid_argument.
struct SolverParams {
  /// Wall-clock budget for the whole solve [ms]; <= 0 or infinite disables the time limit. The
  /// candidate lists and the construction are not interruptible (O(n^2 log K)). When the budget
  /// is hit the result depends on machine speed; otherwise it depends only on the seed.
  double time_budget_ms = 1000.0;
  /// Hard cap on perturbation kicks; 0 = no cap (the stall limit and the time budget stop).
  std::int64_t max_kicks = 0;
  /// Stop after this many consecutive kicks that did not shorten the best tour;
  /// 0 = automatic (grows with n, see kAutoStall*).
  std::int64_t max_stall_kicks = 0;
  /// Candidate neighbours per node (K nearest); clamped to n - 1.
  int neighbour_count = 10;
  /// Longest segment moved by Or-opt (1..3 is usual).
  int or_opt_max_segment = 3;
  /// Longest segment moved by a double-bridge kick; 0 = automatic.
  int kick_max_segment = 0;
  /// Tours with at most this many nodes are solved exactly by enumeration (<= 10).
  int exact_max_nodes = 9;
  /// Seed of the deterministic pseudo-random generator.
  std::uint64_t seed = 1;

  /// Automatic stall limit: max(kAutoStallMin, kAutoStallPerNode * n) kicks.
  static constexpr std::int64_t kAutoStallMin = 1000;
  static constexpr std::int64_t kAutoStallPerNode = 10;

  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Why the improvement loop ended.
enum class StopReason {
  kTrivial,    ///< n small enough to need no search (n <= 3) or solved by enumeration
  kStalled,    ///< max_stall_kicks consecutive kicks without improvement
  kKickLimit,  ///< max_kicks reached
  kTimeLimit,  ///< time_budget_ms reached
};

/// Name of a StopReason ("trivial", "stalled", "kick_limit", "time_limit").
std::string toString(StopReason reason);

/// Outcome of a solve.
struct Result {
  /// Visiting order: a permutation of 0..n-1. Closed tours start at node 0; open paths start at
  /// the requested start node.
  std::vector<std::size_t> order;
  /// Length of `order` (closed tour includes the return edge; open path does not).
  double length = 0.0;
  /// Length of the constructed tour before local search (same convention).
  double initial_length = 0.0;
  /// Perturbation kicks performed.
  std::int64_t kicks = 0;
  /// Kicks that produced a new best tour.
  std::int64_t improvements = 0;
  /// Wall-clock time of the solve [ms].
  double elapsed_ms = 0.0;
  /// Why the search stopped.
  StopReason stop_reason = StopReason::kTrivial;
};

/// Reusable solver; const and thread-compatible (each call has its own state).
class Solver {
 public:
  /// Throws std::invalid_argument on bad params.
  explicit Solver(SolverParams params = {});

  /// Shortest closed tour found through all nodes.
  Result solveTour(const DistanceMatrix& d) const;

  /// Shortest open path found that starts at `start` and ends anywhere.
  /// Throws std::invalid_argument if start >= n (and n > 0).
  Result solvePath(const DistanceMatrix& d, std::size_t start) const;

  const SolverParams& params() const { return params_; }

 private:
  Result solve(const DistanceMatrix& d, long long start_node) const;  // start < 0: closed tour

  SolverParams params_;
};

/// Convenience: Solver(params).solveTour(d).
Result solveTour(const DistanceMatrix& d, const SolverParams& params = {});

/// Convenience: Solver(params).solvePath(d, start).
Result solvePath(const DistanceMatrix& d, std::size_t start, const SolverParams& params = {});

}  // namespace swap::tsp
