#include "tsp/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace swap::tsp {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// splitmix64: tiny, fast and identical on every platform (std distributions are not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform integer in [0, bound), bound > 0.
  int below(int bound) { return static_cast<int>(((next() >> 32) * static_cast<std::uint64_t>(bound)) >> 32); }

 private:
  std::uint64_t state_;
};

/// Row-major costs of the instance actually solved (may include a dummy node).
struct Costs {
  int n = 0;
  const double* d = nullptr;
  std::vector<double> owned;  // used when the matrix had to be extended
  double operator()(int a, int b) const { return d[static_cast<std::size_t>(a) * n + b]; }
};

/// K nearest neighbours per node, sorted by distance (ties by index, for determinism).
std::vector<int> nearestNeighbours(const Costs& c, int k) {
  std::vector<int> out(static_cast<std::size_t>(c.n) * k);
  std::vector<int> best(k);
  std::vector<double> best_d(k);
  for (int i = 0; i < c.n; ++i) {
    const double* row = c.d + static_cast<std::size_t>(i) * c.n;
    int count = 0;
    // Insertion into a short sorted list: one comparison for most j once the list is full.
    // j ascends, so an equal distance never displaces an earlier index.
    for (int j = 0; j < c.n; ++j) {
      if (j == i) continue;
      const double w = row[j];
      if (count == k && w >= best_d[k - 1]) continue;
      int p = count < k ? count++ : k - 1;
      while (p > 0 && best_d[p - 1] > w) {
        best_d[p] = best_d[p - 1];
        best[p] = best[p - 1];
        --p;
      }
      best_d[p] = w;
      best[p] = j;
    }
    std::copy(best.begin(), best.end(), out.begin() + static_cast<std::size_t>(i) * k);
  }
  return out;
}

/// Greedy-edge construction over the candidate edges; leftover fragments are joined by
/// nearest free endpoint. `fixed_a`-`fixed_b` (if >= 0) is forced into the tour first.
std::vector<int> greedyTour(const Costs& c, const std::vector<int>& nbr, int k, int fixed_a, int fixed_b) {
  const int n = c.n;
  struct Edge {
    double w;
    int a, b;
  };
  std::vector<Edge> edges;
  edges.reserve(static_cast<std::size_t>(n) * k);
  for (int i = 0; i < n; ++i) {
    for (int m = 0; m < k; ++m) {
      const int j = nbr[static_cast<std::size_t>(i) * k + m];
      edges.push_back({c(i, j), std::min(i, j), std::max(i, j)});
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& x, const Edge& y) { return std::tie(x.w, x.a, x.b) < std::tie(y.w, y.a, y.b); });

  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<int> adj(static_cast<std::size_t>(n) * 2, -1);
  std::vector<int> degree(n, 0);
  auto tryLink = [&](int a, int b) {
    if (a == b || degree[a] >= 2 || degree[b] >= 2) return;
    const int ra = find(a), rb = find(b);
    if (ra == rb) return;
    parent[ra] = rb;
    adj[2 * a + degree[a]++] = b;
    adj[2 * b + degree[b]++] = a;
  };
  if (fixed_a >= 0) tryLink(fixed_a, fixed_b);
  for (const Edge& e : edges) tryLink(e.a, e.b);

  std::vector<int> endpoints;
  for (int i = 0; i < n; ++i) {
    if (degree[i] < 2) endpoints.push_back(i);
  }
  std::vector<char> visited(n, 0);
  std::vector<int> tour;
  tour.reserve(n);
  auto walkFragment = [&](int from) {
    int prev = -1, cur = from;
    while (cur >= 0) {
      visited[cur] = 1;
      tour.push_back(cur);
      int next = -1;
      for (int s = 0; s < degree[cur]; ++s) {
        const int cand = adj[2 * cur + s];
        if (cand != prev && !visited[cand]) next = cand;
      }
      prev = cur;
      cur = next;
    }
  };
  walkFragment(endpoints.empty() ? 0 : endpoints.front());
  while (static_cast<int>(tour.size()) < n) {
    const int last = tour.back();
    int best = -1;
    double best_w = std::numeric_limits<double>::infinity();
    std::size_t keep = 0;
    for (int e : endpoints) {  // compact visited endpoints away while scanning
      if (visited[e]) continue;
      endpoints[keep++] = e;
      if (c(last, e) < best_w) {
        best_w = c(last, e);
        best = e;
      }
    }
    endpoints.resize(keep);
    walkFragment(best);
  }
  return tour;
}

/// Array tour with a position index; moves are expressed as 2-opt exchanges on cities so they
/// are independent of the current orientation.
class Tour {
 public:
  explicit Tour(std::vector<int> order) : n_(static_cast<int>(order.size())), t_(std::move(order)), pos_(n_) {
    rebuildIndex();
  }
  void assign(const std::vector<int>& order) {
    t_ = order;
    rebuildIndex();
  }
  const std::vector<int>& order() const { return t_; }
  int size() const { return n_; }
  int at(int p) const { return t_[wrap(p)]; }
  int position(int city) const { return pos_[city]; }
  int succ(int city) const {
    const int p = pos_[city] + 1;
    return t_[p == n_ ? 0 : p];
  }
  int pred(int city) const {
    const int p = pos_[city];
    return t_[p == 0 ? n_ - 1 : p - 1];
  }
  int wrap(int p) const { return ((p % n_) + n_) % n_; }

  /// Removes edges {x1,x2}, {y1,y2} and adds {x1,y1}, {x2,y2}. Requires that x2 follows x1
  /// exactly when y2 follows y1 (a valid 2-opt exchange).
  void make2opt(int x1, int x2, int y1, [[maybe_unused]] int y2) {
    if (succ(x1) == x2) {
      reversePath(x2, y1);
    } else {
      reversePath(y1, x2);
    }
  }

  /// Writes `cities` at consecutive positions starting at `first` (wrapping).
  void writeAt(int first, const std::vector<int>& cities) {
    int p = wrap(first);
    for (int city : cities) {
      t_[p] = city;
      pos_[city] = p;
      if (++p == n_) p = 0;
    }
  }

 private:
  void rebuildIndex() {
    for (int p = 0; p < n_; ++p) pos_[t_[p]] = p;
  }
  /// Reverses the path from a to b (following succ); reverses the complement when shorter,
  /// which yields the same cyclic tour.
  void reversePath(int a, int b) {
    int i = pos_[a], j = pos_[b];
    int len = j - i;
    if (len < 0) len += n_;
    len += 1;
    if (2 * len > n_) {
      const int ni = j + 1 == n_ ? 0 : j + 1;
      const int nj = i == 0 ? n_ - 1 : i - 1;
      i = ni;
      j = nj;
      len = n_ - len;
    }
    for (int s = 0; s < len / 2; ++s) {
      const int ci = t_[i], cj = t_[j];
      t_[i] = cj;
      pos_[cj] = i;
      t_[j] = ci;
      pos_[ci] = j;
      if (++i == n_) i = 0;
      if (--j < 0) j = n_ - 1;
    }
  }

  int n_;
  std::vector<int> t_;
  std::vector<int> pos_;
};

double closedLength(const Costs& c, const std::vector<int>& order) {
  double total = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k) total += c(order[k], order[(k + 1) % order.size()]);
  return total;
}

/// Exact closed tour by enumeration with node 0 fixed (n <= 10).
std::vector<int> exactTour(const Costs& c) {
  std::vector<int> perm(c.n);
  std::iota(perm.begin(), perm.end(), 0);
  std::vector<int> best = perm;
  double best_len = closedLength(c, perm);
  while (std::next_permutation(perm.begin() + 1, perm.end())) {
    if (perm[1] > perm.back()) continue;  // each undirected tour once
    const double len = closedLength(c, perm);
    if (len < best_len) {
      best_len = len;
      best = perm;
    }
  }
  return best;
}

struct SearchOutcome {
  std::vector<int> order;
  std::vector<int> initial_order;  // construction; empty when solved without search
  std::int64_t kicks = 0;
  std::int64_t improvements = 0;
  StopReason reason = StopReason::kTrivial;
};

/// Iterated local search over a closed tour of `c`.
class Engine {
 public:
  Engine(const Costs& c, const SolverParams& params, double eps, Clock::time_point deadline, bool has_deadline)
      : c_(c),
        p_(params),
        eps_(eps),
        deadline_(deadline),
        has_deadline_(has_deadline),
        rng_(params.seed),
        k_(std::min(params.neighbour_count, c.n - 1)),
        nbr_(nearestNeighbours(c, k_)),
        nbr_dist_(nbr_.size()),
        tour_({}),
        queue_(c.n),
        queued_(c.n, 0) {}

  SearchOutcome run(int fixed_a, int fixed_b) {
    SearchOutcome out;
    for (std::size_t q = 0; q < nbr_.size(); ++q) nbr_dist_[q] = c_(static_cast<int>(q / k_), nbr_[q]);
    out.initial_order = greedyTour(c_, nbr_, k_, fixed_a, fixed_b);
    tour_ = Tour(out.initial_order);
    double len = closedLength(c_, tour_.order());
    for (int p = 0; p < c_.n; ++p) push(tour_.at(p));
    len -= localSearch();
    std::vector<int> best = tour_.order();
    double best_len = len;

    const int n = c_.n;
    const std::int64_t max_stall = p_.max_stall_kicks > 0
                                       ? p_.max_stall_kicks
                                       : std::max(SolverParams::kAutoStallMin, SolverParams::kAutoStallPerNode * n);
    const int max_seg =
        p_.kick_max_segment > 0 ? std::min(p_.kick_max_segment, (n - 2) / 2) : std::max(1, std::min(30, (n - 2) / 4));
    std::int64_t stall = 0;
    out.reason = StopReason::kStalled;
    while (true) {
      if (p_.max_kicks > 0 && out.kicks >= p_.max_kicks) {
        out.reason = StopReason::kKickLimit;
        break;
      }
      if (stall >= max_stall) {
        out.reason = StopReason::kStalled;
        break;
      }
      if (timeUp()) {
        out.reason = StopReason::kTimeLimit;
        break;
      }
      len += doubleBridge(max_seg);
      ++out.kicks;
      len -= localSearch();
#ifdef SWAP_TSP_SELF_CHECK
      if (std::abs(len - closedLength(c_, tour_.order())) > 1e-6 * std::max(1.0, len)) {
        throw std::logic_error("tsp self-check: tracked length drifted");
      }
#endif
      if (len < best_len - eps_) {
        best = tour_.order();
        best_len = len;
        stall = 0;
        ++out.improvements;
      } else if (len <= best_len + eps_) {
        best = tour_.order();  // sideways move: keep it, it helps escape plateaus
        best_len = len;
        ++stall;
      } else {
        tour_.assign(best);
        len = best_len;
        ++stall;
      }
    }
    out.order = std::move(best);
    return out;
  }

 private:
  double d(int a, int b) const { return c_(a, b); }
  const int* neighbours(int city) const { return nbr_.data() + static_cast<std::size_t>(city) * k_; }
  /// Distances to neighbours(city), cached: the matrix lookups are the cache misses.
  const double* neighbourDist(int city) const { return nbr_dist_.data() + static_cast<std::size_t>(city) * k_; }

  bool timeUp() const { return has_deadline_ && Clock::now() >= deadline_; }

  void push(int city) {
    if (queued_[city]) return;
    queued_[city] = 1;
    queue_[(qhead_ + qsize_) % c_.n] = city;
    ++qsize_;
  }
  int pop() {
    const int city = queue_[qhead_];
    qhead_ = (qhead_ + 1) % c_.n;
    --qsize_;
    queued_[city] = 0;
    return city;
  }

  /// Runs moves until no queued city improves; returns the total gain.
  double localSearch() {
    double total = 0.0;
    int since_clock = 0;
    while (qsize_ > 0) {
      if (has_deadline_ && ++since_clock == 256) {
        since_clock = 0;
        if (timeUp()) {
          while (qsize_ > 0) pop();
          break;
        }
      }
      const int a = pop();
      double gain = 0.0;
      if (try2opt(a, gain) || tryOrOpt(a, gain) || tryOr3opt(a, gain)) {
        total += gain;
        push(a);
      }
    }
    return total;
  }

  void pushAll(std::initializer_list<int> cities) {
    for (int city : cities) push(city);
  }

  /// 2-opt: replace (a, b) and (c, e) by (a, c) and (b, e), with c a candidate of a.
  bool try2opt(int a, double& gain) {
    for (int dir = 0; dir < 2; ++dir) {
      const int b = dir == 0 ? tour_.succ(a) : tour_.pred(a);
      const double dab = d(a, b);
      const int* nb = neighbours(a);
      const double* nd = neighbourDist(a);
      for (int m = 0; m < k_; ++m) {
        const int c = nb[m];
        const double dac = nd[m];
        if (dac >= dab - eps_) break;
        const int e = dir == 0 ? tour_.succ(c) : tour_.pred(c);
        if (c == b || e == a) continue;
        const double g = dab + d(c, e) - dac - d(b, e);
        if (g > eps_) {
          tour_.make2opt(a, b, c, e);
          pushAll({a, b, c, e});
          gain = g;
          return true;
        }
      }
    }
    return false;
  }

  /// Or-opt: move the segment of 1..L cities that starts at `a` (either direction) between a
  /// candidate c of a and one of c's tour neighbours, in the orientation that puts a next to c.
  bool tryOrOpt(int a, double& gain) {
    const int n = c_.n;
    for (int dir = 0; dir < 2; ++dir) {
      const int p = dir == 0 ? tour_.pred(a) : tour_.succ(a);
      int e = a;
      for (int len = 1; len <= p_.or_opt_max_segment && len + 4 <= n; ++len) {
        if (len > 1) e = dir == 0 ? tour_.succ(e) : tour_.pred(e);
        const int nx = dir == 0 ? tour_.succ(e) : tour_.pred(e);
        const double removal = d(p, a) + d(e, nx) - d(p, nx);
        if (removal <= eps_) continue;
        const int pa = tour_.position(a);
        auto inSegment = [&](int x) {
          int off = dir == 0 ? tour_.position(x) - pa : pa - tour_.position(x);
          if (off < 0) off += n;
          return off < len;
        };
        const int* nb = neighbours(a);
        const double* nd = neighbourDist(a);
        for (int m = 0; m < k_; ++m) {
          const int c = nb[m];
          const double dac = nd[m];
          if (dac >= removal - eps_) break;
          if (inSegment(c)) continue;
          for (int side = 0; side < 2; ++side) {
            const int f = side == 0 ? tour_.succ(c) : tour_.pred(c);
            if (inSegment(f)) continue;
            const double g = removal + d(c, f) - dac - d(f, e);
            if (g > eps_) {
              moveSegment(a, e, p, nx, c, f);
              pushAll({a, e, p, nx, c, f});
              gain = g;
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  /// Sequential 3-opt of the "or3opt" kind, as in Lin-Kernighan's third level: remove (t1,t2)
  /// and (t3,t4) with t4 after t3 (so no 2-opt closes), add (t2,t3), then break an edge (t5,t6)
  /// of the cycle t2..t3 and add (t4,t5), (t6,t1). Reconnects the two pieces of t2..t3 either
  /// swapped or both reversed. t3 is a candidate of t2, t5 a candidate of t4.
  bool tryOr3opt(int t1, double& gain) {
    const int n = c_.n;
    for (int dir = 0; dir < 2; ++dir) {
      auto next = [&](int x) { return dir == 0 ? tour_.succ(x) : tour_.pred(x); };
      auto prev = [&](int x) { return dir == 0 ? tour_.pred(x) : tour_.succ(x); };
      auto offset = [&](int from, int x) {  // steps from `from` to x along `next`
        int off = dir == 0 ? tour_.position(x) - tour_.position(from) : tour_.position(from) - tour_.position(x);
        return off < 0 ? off + n : off;
      };
      const int t2 = next(t1);
      const double d12 = d(t1, t2);
      const int* nb2 = neighbours(t2);
      const double* nd2 = neighbourDist(t2);
      for (int m3 = 0; m3 < k_; ++m3) {
        const int t3 = nb2[m3];
        const double g1 = d12 - nd2[m3];
        if (g1 <= eps_) break;
        const int t4 = next(t3);
        if (t3 == t1 || t4 == t1) continue;
        const int span = offset(t2, t3);  // t3 must follow t2 before t1 comes round again
        const double g1b = g1 + d(t3, t4);
        const int* nb4 = neighbours(t4);
        const double* nd4 = neighbourDist(t4);
        for (int m5 = 0; m5 < k_; ++m5) {
          const int t5 = nb4[m5];
          const double g2 = g1b - nd4[m5];
          if (g2 <= eps_) break;
          if (offset(t2, t5) > span) continue;  // t5 must lie on t2..t3
          for (int side = 0; side < 2; ++side) {
            if ((side == 0 && t5 == t3) || (side == 1 && t5 == t2)) continue;
            const int t6 = side == 0 ? next(t5) : prev(t5);
            const double g = g2 + d(t5, t6) - d(t6, t1);
            if (g > eps_) {
              // p, q: the broken edge (t5, t6) in `next` order, q = next(p).
              const int p = side == 0 ? t5 : t6;
              const int q = side == 0 ? t6 : t5;
              tour_.make2opt(t1, t2, p, q);                 // t1 p..t2 q..t3 t4
              tour_.make2opt(t2, q, t3, t4);                // t1 p..t2 t3..q t4   (both pieces reversed)
              if (side == 0) tour_.make2opt(t1, p, q, t4);  // t1 q..t3 t2..p t4 (swapped)
              pushAll({t1, t2, t3, t4, t5, t6});
              gain = g;
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  /// Moves segment s1..s2 (p next to s1, nx next to s2) between c and f, adding edges
  /// (p, nx), (c, s1), (f, s2). Done as two or three 2-opt exchanges.
  void moveSegment(int s1, int s2, int p, int nx, int c, int f) {
    const int next_to_c = s1;
    if (c == p || f == p) {  // mirror so that the target edge never touches p
      std::swap(s1, s2);
      std::swap(p, nx);
    }
    const bool forward = tour_.succ(s2) == nx;
    // c1 is the end of the target edge met first when walking from nx away from the segment.
    const bool c_first = forward ? tour_.succ(c) == f : tour_.pred(c) == f;
    const int c1 = c_first ? c : f;
    const int f1 = c_first ? f : c;
    const int want_next_to_c1 = c_first ? next_to_c : (next_to_c == s1 ? s2 : s1);
    tour_.make2opt(p, s1, c1, f1);                                          // p c1 ... nx s2..s1 f1
    if (c1 != nx) tour_.make2opt(p, c1, nx, s2);                            // p nx ... c1 s2..s1 f1
    if (s1 != s2 && want_next_to_c1 == s1) tour_.make2opt(c1, s2, s1, f1);  // c1 s1..s2 f1
  }

  /// Segment-local double bridge: A B C D -> A C B D with short B, C. Returns the length change.
  double doubleBridge(int max_seg) {
    const int n = c_.n;
    const int l1 = 1 + rng_.below(max_seg);
    const int l2 = 1 + rng_.below(max_seg);
    const int i = rng_.below(n);
    const int a_end = tour_.at(i);
    const int b_first = tour_.at(i + 1), b_last = tour_.at(i + l1);
    const int c_first = tour_.at(i + l1 + 1), c_last = tour_.at(i + l1 + l2);
    const int d_first = tour_.at(i + l1 + l2 + 1);
    const double delta = d(a_end, c_first) + d(c_last, b_first) + d(b_last, d_first) - d(a_end, b_first) -
                         d(b_last, c_first) - d(c_last, d_first);
    kick_buf_.clear();
    for (int q = 0; q < l2; ++q) kick_buf_.push_back(tour_.at(i + l1 + 1 + q));
    for (int q = 0; q < l1; ++q) kick_buf_.push_back(tour_.at(i + 1 + q));
    tour_.writeAt(i + 1, kick_buf_);
    pushAll({a_end, b_first, b_last, c_first, c_last, d_first});
    return delta;
  }

  const Costs& c_;
  const SolverParams& p_;
  double eps_;
  Clock::time_point deadline_;
  bool has_deadline_;
  Rng rng_;
  int k_;
  std::vector<int> nbr_;
  std::vector<double> nbr_dist_;
  Tour tour_;
  std::vector<int> queue_;
  std::vector<char> queued_;
  int qhead_ = 0;
  int qsize_ = 0;
  std::vector<int> kick_buf_;
};

/// Solves a closed tour on `c`; returns the best order found (any rotation).
SearchOutcome solveClosed(const Costs& c, const SolverParams& params, double eps, Clock::time_point start, int fixed_a,
                          int fixed_b) {
  SearchOutcome out;
  if (c.n <= 3) {
    out.order.resize(c.n);
    std::iota(out.order.begin(), out.order.end(), 0);
    return out;
  }
  if (c.n <= params.exact_max_nodes) {
    out.order = exactTour(c);
    return out;
  }
  // Budgets beyond ~30 years (or infinite) mean "no limit"; they would overflow the clock.
  const bool has_deadline = params.time_budget_ms > 0.0 && params.time_budget_ms < 1e12;
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(
                                    has_deadline ? params.time_budget_ms : 0.0));
  Engine engine(c, params, eps, deadline, has_deadline);
  return engine.run(fixed_a, fixed_b);
}

/// Tolerance for "strictly better": far above rounding noise, far below any real improvement.
double improvementEpsilon(double max_distance) { return 1e-10 * std::max(max_distance, 1e-300); }

}  // namespace

void SolverParams::validate() const {
  if (std::isnan(time_budget_ms)) throw std::invalid_argument("SolverParams.time_budget_ms is NaN");
  if (max_kicks < 0) throw std::invalid_argument("SolverParams.max_kicks must be >= 0");
  if (max_stall_kicks < 0) throw std::invalid_argument("SolverParams.max_stall_kicks must be >= 0");
  if (neighbour_count < 2 || neighbour_count > 1000) {
    throw std::invalid_argument("SolverParams.neighbour_count must be in [2, 1000]");
  }
  if (or_opt_max_segment < 1 || or_opt_max_segment > 10) {
    throw std::invalid_argument("SolverParams.or_opt_max_segment must be in [1, 10]");
  }
  if (kick_max_segment < 0) throw std::invalid_argument("SolverParams.kick_max_segment must be >= 0");
  if (exact_max_nodes < 0 || exact_max_nodes > 10) {
    throw std::invalid_argument("SolverParams.exact_max_nodes must be in [0, 10]");
  }
}

std::string toString(StopReason reason) {
  switch (reason) {
    case StopReason::kTrivial:
      return "trivial";
    case StopReason::kStalled:
      return "stalled";
    case StopReason::kKickLimit:
      return "kick_limit";
    case StopReason::kTimeLimit:
      return "time_limit";
  }
  return "unknown";
}

Solver::Solver(SolverParams params) : params_(params) { params_.validate(); }

namespace {

/// Closed order of the solved costs -> visiting order of the caller's nodes. For a path the
/// dummy is dropped and the order is oriented to start at `start_node`.
std::vector<std::size_t> toOrder(std::vector<int> closed, int dummy, int start_node) {
  if (dummy < 0) {
    std::rotate(closed.begin(), std::find(closed.begin(), closed.end(), 0), closed.end());
    return {closed.begin(), closed.end()};
  }
  std::rotate(closed.begin(), std::find(closed.begin(), closed.end(), dummy), closed.end());
  if (closed.size() > 2 && closed[1] != start_node) std::reverse(closed.begin() + 1, closed.end());
  if (closed[1] != start_node) {
    throw std::logic_error("solvePath: internal error, start node not next to the path anchor");
  }
  return {closed.begin() + 1, closed.end()};
}

}  // namespace

namespace {

/// Nodes at distance 0 with identical rows are interchangeable; solving over one
/// representative per group keeps the candidate lists useful when points repeat.
struct DuplicateGroups {
  std::vector<int> reps;                  // lowest index of each group, ascending
  std::vector<int> group_of;              // node -> group index
  std::vector<std::vector<int>> members;  // group -> nodes, ascending
};

DuplicateGroups groupDuplicates(const DistanceMatrix& d) {
  const int n = static_cast<int>(d.size());
  DuplicateGroups g;
  g.group_of.assign(n, -1);
  const double* v = d.values().data();
  auto sameRow = [&](int a, int b) {
    return std::equal(v + static_cast<std::size_t>(a) * n, v + static_cast<std::size_t>(a + 1) * n,
                      v + static_cast<std::size_t>(b) * n);
  };
  for (int i = 0; i < n; ++i) {
    int found = -1;
    int tries = 0;  // bounds the work on non-metric matrices with many zeros
    for (int j = 0; j < i && tries < 8; ++j) {
      if (v[static_cast<std::size_t>(i) * n + j] != 0.0 || g.reps[g.group_of[j]] != j) continue;
      ++tries;
      // Columns i and j agree too, as d(i,i) = d(j,j) = d(i,j) = 0.
      if (sameRow(i, j)) {
        found = g.group_of[j];
        break;
      }
    }
    if (found < 0) {
      found = static_cast<int>(g.reps.size());
      g.reps.push_back(i);
      g.members.emplace_back();
    }
    g.group_of[i] = found;
    g.members[found].push_back(i);
  }
  return g;
}

}  // namespace

Result Solver::solve(const DistanceMatrix& d, long long start_node) const {
  const auto start = Clock::now();
  const bool open = start_node >= 0;
  const DuplicateGroups groups = groupDuplicates(d);
  const std::size_t r = groups.reps.size();
  const bool reduced = r < d.size();

  // Costs over the group representatives, plus for an open path a dummy node at cost 0 from
  // the start and cost M from all others; M exceeds any path length, so no accepted tour
  // gives up the dummy-start edge and the dummy's other edge marks the free end.
  Costs c;
  const std::size_t m = open ? r + 1 : r;
  c.n = static_cast<int>(m);
  if (!open && !reduced) {
    c.d = d.values().data();
  } else {
    c.owned.assign(m * m, 0.0);
    for (std::size_t a = 0; a < r; ++a) {
      for (std::size_t b = 0; b < r; ++b) c.owned[a * m + b] = d(groups.reps[a], groups.reps[b]);
    }
    c.d = c.owned.data();
  }
  int dummy = -1, s = -1;
  if (open) {
    const double big = static_cast<double>(r + 1) * std::max(d.maxDistance(), 1.0) + 1.0;
    dummy = static_cast<int>(r);
    s = groups.group_of[static_cast<std::size_t>(start_node)];
    for (std::size_t a = 0; a < r; ++a) {
      const double w = static_cast<int>(a) == s ? 0.0 : big;
      c.owned[a * m + r] = w;
      c.owned[r * m + a] = w;
    }
  }
  SearchOutcome out = solveClosed(c, params_, improvementEpsilon(d.maxDistance()), start, dummy, s);

  // Back to the caller's nodes: each group's members in a row, the start first in its group.
  auto expand = [&](std::vector<int> closed) {
    std::vector<std::size_t> order;
    order.reserve(d.size());
    for (std::size_t g : toOrder(std::move(closed), dummy, s)) {
      if (open && static_cast<int>(g) == s) order.push_back(static_cast<std::size_t>(start_node));
      for (int node : groups.members[g]) {
        if (!open || node != start_node) order.push_back(static_cast<std::size_t>(node));
      }
    }
    return order;
  };
  auto length = [&](const std::vector<std::size_t>& order) {
    return open ? pathLength(d, order) : tourLength(d, order);
  };
  Result result;
  result.order = expand(std::move(out.order));
  result.length = length(result.order);
  result.initial_length = out.initial_order.empty() ? result.length : length(expand(std::move(out.initial_order)));
  result.kicks = out.kicks;
  result.improvements = out.improvements;
  result.stop_reason = out.reason;
  result.elapsed_ms = msSince(start);
  return result;
}

Result Solver::solveTour(const DistanceMatrix& d) const { return solve(d, -1); }

Result Solver::solvePath(const DistanceMatrix& d, std::size_t start_node) const {
  if (start_node >= d.size()) {
    throw std::invalid_argument("solvePath: start node " + std::to_string(start_node) +
                                " out of range for n = " + std::to_string(d.size()));
  }
  return solve(d, static_cast<long long>(start_node));
}

Result solveTour(const DistanceMatrix& d, const SolverParams& params) { return Solver(params).solveTour(d); }

Result solvePath(const DistanceMatrix& d, std::size_t start, const SolverParams& params) {
  return Solver(params).solvePath(d, start);
}

}  // namespace swap::tsp
