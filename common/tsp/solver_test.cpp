#include "tsp/solver.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>

#include "tsp/tsplib.hpp"

namespace swap::tsp {
namespace {

using Points = std::vector<std::array<double, 3>>;

Points randomPoints(std::size_t n, unsigned seed, double scale = 1000.0) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, scale);
  Points pts(n);
  for (auto& p : pts) p = {u(gen), u(gen), 0.0};
  return pts;
}

/// Exact optimum by enumeration (test oracle, n <= 10).
double bruteForceTour(const DistanceMatrix& d) {
  std::vector<std::size_t> perm(d.size());
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, tourLength(d, perm));
  } while (std::next_permutation(perm.begin() + 1, perm.end()));
  return best;
}

double bruteForcePath(const DistanceMatrix& d, std::size_t start) {
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i != start) rest.push_back(i);
  }
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<std::size_t> order{start};
    order.insert(order.end(), rest.begin(), rest.end());
    best = std::min(best, pathLength(d, order));
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

SolverParams deterministic() {
  SolverParams p;
  p.time_budget_ms = 0.0;  // no wall-clock dependence
  return p;
}

SolverParams heuristicOnly() {
  SolverParams p = deterministic();
  p.exact_max_nodes = 0;  // exercise the local search even on tiny instances
  return p;
}

TEST(DistanceMatrix, RejectsBadValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(DistanceMatrix(2, {0, nan, nan, 0}), std::invalid_argument);
  EXPECT_THROW(DistanceMatrix(2, {0, inf, inf, 0}), std::invalid_argument);
  EXPECT_THROW(DistanceMatrix(2, {0, -1, -1, 0}), std::invalid_argument);
  EXPECT_THROW(DistanceMatrix(2, {0, 1, 2, 0}), std::invalid_argument);
  EXPECT_THROW(DistanceMatrix(2, {0, 1, 1}), std::invalid_argument);
  EXPECT_THROW(DistanceMatrix::fromFunction(3, [](std::size_t i, std::size_t j) { return double(i * 10 + j); }),
               std::invalid_argument);
  EXPECT_THROW(DistanceMatrix::fromPoints({{0, 0, 0}, {nan, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(DistanceMatrix::fromFunction(DistanceMatrix::kMaxNodes + 1, [](auto, auto) { return 1.0; }),
               std::invalid_argument);
  try {
    DistanceMatrix(3, {0, 1, 2, 1, 0, 3, 2, 4, 0});
    FAIL() << "asymmetric matrix accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("asymmetric"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("(1, 2)"));
  }
}

TEST(DistanceMatrix, AcceptsTinyAsymmetryAndIgnoresDiagonal) {
  const DistanceMatrix d(2, {7.0, 1.0, 1.0 + 1e-12, std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(d(0, 0), 0.0);
  EXPECT_EQ(d(1, 1), 0.0);
  EXPECT_EQ(d(0, 1), d(1, 0));
  EXPECT_THROW(d.at(2, 0), std::out_of_range);
}

TEST(SolverParams, Validation) {
  SolverParams p;
  p.neighbour_count = 1;
  EXPECT_THROW(Solver{p}, std::invalid_argument);
  p = {};
  p.max_kicks = -1;
  EXPECT_THROW(Solver{p}, std::invalid_argument);
  p = {};
  p.or_opt_max_segment = 0;
  EXPECT_THROW(Solver{p}, std::invalid_argument);
  p = {};
  p.time_budget_ms = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Solver{p}, std::invalid_argument);
  p = {};
  p.exact_max_nodes = 11;
  EXPECT_THROW(Solver{p}, std::invalid_argument);
}

TEST(Solver, TrivialSizes) {
  const DistanceMatrix empty;
  auto r = solveTour(empty);
  EXPECT_TRUE(r.order.empty());
  EXPECT_EQ(r.length, 0.0);
  EXPECT_THROW(solvePath(empty, 0), std::invalid_argument);

  const auto one = DistanceMatrix::fromPoints({{1, 2, 3}});
  EXPECT_EQ(solveTour(one).order, std::vector<std::size_t>{0});
  r = solvePath(one, 0);
  EXPECT_EQ(r.order, std::vector<std::size_t>{0});
  EXPECT_EQ(r.length, 0.0);
  EXPECT_THROW(solvePath(one, 1), std::invalid_argument);

  const auto two = DistanceMatrix::fromPoints({{0, 0, 0}, {3, 4, 0}});
  EXPECT_DOUBLE_EQ(solveTour(two).length, 10.0);
  r = solvePath(two, 1);
  EXPECT_EQ(r.order, (std::vector<std::size_t>{1, 0}));
  EXPECT_DOUBLE_EQ(r.length, 5.0);

  const auto three = DistanceMatrix::fromPoints({{0, 0, 0}, {4, 0, 0}, {0, 3, 0}});
  EXPECT_DOUBLE_EQ(solveTour(three).length, 12.0);
  r = solvePath(three, 2);  // from (0,3): best is -> (0,0) -> (4,0) = 3 + 4
  EXPECT_EQ(r.order, (std::vector<std::size_t>{2, 0, 1}));
  EXPECT_DOUBLE_EQ(r.length, 7.0);
}

TEST(Solver, UnitSquareBothWays) {
  // Listed so that the identity order crosses itself.
  const auto d = DistanceMatrix::fromPoints({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}});
  for (const SolverParams& p : {deterministic(), heuristicOnly()}) {
    const auto r = solveTour(d, p);
    EXPECT_DOUBLE_EQ(r.length, 4.0);
    EXPECT_TRUE(isPermutation(r.order, 4));
    EXPECT_EQ(r.order.front(), 0u);
    const auto path = solvePath(d, 1, p);
    EXPECT_DOUBLE_EQ(path.length, 3.0);
    EXPECT_EQ(path.order.front(), 1u);
  }
}

TEST(Solver, CollinearPoints) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  Points pts(60);
  for (auto& p : pts) p = {u(gen), 0.0, 0.0};
  const auto [lo, hi] = std::minmax_element(pts.begin(), pts.end());
  const double span = (*hi)[0] - (*lo)[0];
  const auto d = DistanceMatrix::fromPoints(pts);
  EXPECT_NEAR(solveTour(d, deterministic()).length, 2.0 * span, 1e-9);
  const auto from_lo = static_cast<std::size_t>(lo - pts.begin());
  EXPECT_NEAR(solvePath(d, from_lo, deterministic()).length, span, 1e-9);
  // From an inner point the best path runs to the nearer end first, then across.
  const std::size_t mid = from_lo == 0 ? 1 : 0;
  const double x = pts[mid][0];
  const double expected = span + std::min(x - (*lo)[0], (*hi)[0] - x);
  const auto path = solvePath(d, mid, deterministic());
  EXPECT_NEAR(path.length, expected, 1e-9);
  EXPECT_EQ(path.order.front(), mid);
}

TEST(Solver, DuplicatePoints) {
  const auto same = DistanceMatrix::fromPoints(Points(25, {5, 5, 5}));
  auto r = solveTour(same, deterministic());
  EXPECT_EQ(r.length, 0.0);
  EXPECT_TRUE(isPermutation(r.order, 25));
  // Four corners of a square, each repeated five times: optimum is still the perimeter.
  Points pts;
  for (int rep = 0; rep < 5; ++rep) {
    for (auto corner : Points{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}}) pts.push_back(corner);
  }
  const auto d = DistanceMatrix::fromPoints(pts);
  r = solveTour(d, deterministic());
  EXPECT_NEAR(r.length, 8.0, 1e-12);
  EXPECT_TRUE(isPermutation(r.order, pts.size()));
  const auto path = solvePath(d, 7, deterministic());
  EXPECT_NEAR(path.length, 6.0, 1e-12);
  EXPECT_EQ(path.order.front(), 7u);
}

TEST(Solver, ConvexPolygonIsSolvedExactly) {
  // Points on a circle in scrambled order: the optimum is the polygon, 2-opt-optimal too.
  const std::size_t n = 200;
  std::vector<std::size_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  std::shuffle(ids.begin(), ids.end(), std::mt19937(5));
  Points pts(n);
  const double pi = std::acos(-1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * pi * static_cast<double>(ids[i]) / static_cast<double>(n);
    pts[i] = {100.0 * std::cos(a), 100.0 * std::sin(a), 0.0};
  }
  const auto r = solveTour(DistanceMatrix::fromPoints(pts), deterministic());
  EXPECT_NEAR(r.length, static_cast<double>(n) * 200.0 * std::sin(pi / static_cast<double>(n)), 1e-6);
}

TEST(Solver, EvenGridReachesOptimum) {
  Points pts;
  for (int x = 0; x < 10; ++x) {
    for (int y = 0; y < 10; ++y) pts.push_back({double(x), double(y), 0.0});
  }
  std::shuffle(pts.begin(), pts.end(), std::mt19937(11));
  const auto r = solveTour(DistanceMatrix::fromPoints(pts), deterministic());
  EXPECT_NEAR(r.length, 100.0, 1e-9);  // a 10x10 unit grid has a Hamiltonian cycle of length 100
}

TEST(Solver, MatchesBruteForceOnSmallRandomInstances) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const std::size_t n = 4 + seed % 6;  // 4..9
    const auto d = DistanceMatrix::fromPoints(randomPoints(n, seed));
    const double opt = bruteForceTour(d);
    EXPECT_NEAR(solveTour(d, deterministic()).length, opt, 1e-9) << "exact, n=" << n;
    EXPECT_NEAR(solveTour(d, heuristicOnly()).length, opt, 1e-9) << "heuristic, n=" << n << " seed " << seed;
    const std::size_t start = seed % n;
    const double opt_path = bruteForcePath(d, start);
    for (const SolverParams& p : {deterministic(), heuristicOnly()}) {
      const auto r = solvePath(d, start, p);
      EXPECT_NEAR(r.length, opt_path, 1e-9) << "path, n=" << n << " seed " << seed;
      EXPECT_EQ(r.order.front(), start);
      EXPECT_TRUE(isPermutation(r.order, n));
    }
  }
}

TEST(Solver, OpenPathStartsAtStartAndIsPermutation) {
  const auto d = DistanceMatrix::fromPoints(randomPoints(120, 42));
  for (std::size_t start : {0u, 17u, 119u}) {
    const auto r = solvePath(d, start, deterministic());
    ASSERT_TRUE(isPermutation(r.order, 120));
    EXPECT_EQ(r.order.front(), start);
    EXPECT_NEAR(r.length, pathLength(d, r.order), 1e-9);
    EXPECT_LE(r.length, r.initial_length + 1e-9);
    // An open path is never longer than the best closed tour.
    EXPECT_LT(r.length, solveTour(d, deterministic()).length);
  }
}

TEST(Solver, NeverWorseThanConstructionAndImproves) {
  const auto d = DistanceMatrix::fromPoints(randomPoints(300, 7));
  const auto r = solveTour(d, deterministic());
  ASSERT_TRUE(isPermutation(r.order, 300));
  EXPECT_NEAR(r.length, tourLength(d, r.order), 1e-6);
  EXPECT_LT(r.length, r.initial_length);  // greedy is ~15% above a local optimum here
  EXPECT_GT(r.kicks, 0);
  EXPECT_EQ(r.stop_reason, StopReason::kStalled);
}

TEST(Solver, DeterministicForASeed) {
  const auto d = DistanceMatrix::fromPoints(randomPoints(150, 9));
  SolverParams p = deterministic();
  p.seed = 77;
  const auto a = solveTour(d, p);
  const auto b = solveTour(d, p);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.kicks, b.kicks);
  const auto pa = solvePath(d, 3, p);
  const auto pb = solvePath(d, 3, p);
  EXPECT_EQ(pa.order, pb.order);
}

TEST(Solver, KickAndTimeLimits) {
  const auto d = DistanceMatrix::fromPoints(randomPoints(200, 13));
  SolverParams p = deterministic();
  p.max_kicks = 5;
  auto r = solveTour(d, p);
  EXPECT_EQ(r.kicks, 5);
  EXPECT_EQ(r.stop_reason, StopReason::kKickLimit);

  const auto big = DistanceMatrix::fromPoints(randomPoints(1500, 14));
  p = deterministic();
  p.max_kicks = 1;
  const double setup_ms = solveTour(big, p).elapsed_ms;  // candidate lists, greedy, first descent
  p = SolverParams{};
  p.time_budget_ms = 30.0;
  p.max_stall_kicks = 1'000'000'000;
  r = solveTour(big, p);
  EXPECT_EQ(r.stop_reason, StopReason::kTimeLimit);
  EXPECT_TRUE(isPermutation(r.order, 1500));
  EXPECT_LT(r.elapsed_ms, std::max(setup_ms, 30.0) + 250.0);
}

TEST(Solver, AcceptsACallbackMetric) {
  // Manhattan distances through the callback constructor.
  const Points pts = randomPoints(40, 21, 100.0);
  const auto d = DistanceMatrix::fromFunction(pts.size(), [&](std::size_t i, std::size_t j) {
    return std::abs(pts[i][0] - pts[j][0]) + std::abs(pts[i][1] - pts[j][1]);
  });
  const auto r = solveTour(d, deterministic());
  EXPECT_TRUE(isPermutation(r.order, 40));
  EXPECT_NEAR(r.length, tourLength(d, r.order), 1e-9);
}

TEST(Solver, Berlin52FromSharedData) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs;
  if (const char* shared = std::getenv("SWAP_SHARED_DIR")) dirs.emplace_back(fs::path(shared) / "data/tsplib");
  dirs.emplace_back(fs::path(SWAP_TSP_SOURCE_DIR) / "../../../shared/data/tsplib");
  dirs.emplace_back("/work/shared/data/tsplib");
  for (const auto& dir : dirs) {
    const fs::path file = dir / "berlin52.tsp";
    if (!fs::exists(file)) continue;
    const auto inst = readTsplib(file.string());
    const auto r = solveTour(inst.distances, deterministic());
    EXPECT_LE(r.length, 7542.0 * 1.01);
    EXPECT_GE(r.length, 7542.0);  // the known optimum
    return;
  }
  GTEST_SKIP() << "berlin52.tsp not found (set SWAP_SHARED_DIR)";
}

}  // namespace
}  // namespace swap::tsp
