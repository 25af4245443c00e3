#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace swap::tsp {

/// Dense symmetric distance matrix: finite, non-negative, validated on construction.
/// The diagonal is ignored (stored as 0). Memory is n*n doubles.
class DistanceMatrix {
 public:
  /// Largest accepted number of nodes (dense storage: 20000^2 doubles is 3.2 GB).
  static constexpr std::size_t kMaxNodes = 20000;
  /// Default relative tolerance when checking d(i,j) == d(j,i).
  static constexpr double kDefaultSymmetryTolerance = 1e-9;

  /// Empty matrix (n = 0).
  DistanceMatrix() = default;

  /// From a row-major n*n array. Throws std::invalid_argument when the array is not n*n or an
  /// off-diagonal entry is non-finite, negative or differs from its mirror by more than
  /// `symmetry_tolerance` (relative, with an absolute floor of the same size).
  DistanceMatrix(std::size_t n, std::vector<double> row_major, double symmetry_tolerance = kDefaultSymmetryTolerance);

  /// Evaluates `distance(i, j)` for every ordered pair i != j and validates as above.
  static DistanceMatrix fromFunction(std::size_t n, const std::function<double(std::size_t, std::size_t)>& distance,
                                     double symmetry_tolerance = kDefaultSymmetryTolerance);

  /// Euclidean distances between 3-D points (use z = 0 for planar points).
  static DistanceMatrix fromPoints(const std::vector<std::array<double, 3>>& points);

  /// Number of nodes.
  std::size_t size() const { return n_; }

  /// Distance between nodes i and j (no bounds check).
  double operator()(std::size_t i, std::size_t j) const { return d_[i * n_ + j]; }

  /// Distance with bounds check; throws std::out_of_range.
  double at(std::size_t i, std::size_t j) const;

  /// Row-major n*n storage.
  const std::vector<double>& values() const { return d_; }

  /// Largest entry (0 for n < 2).
  double maxDistance() const { return max_; }

 private:
  std::size_t n_ = 0;
  std::vector<double> d_;
  double max_ = 0.0;
};

/// Length of the closed tour visiting `order` and returning to its first node.
/// Throws std::invalid_argument if an index is out of range.
double tourLength(const DistanceMatrix& d, const std::vector<std::size_t>& order);

/// Length of the open path visiting `order` (no return edge).
double pathLength(const DistanceMatrix& d, const std::vector<std::size_t>& order);

/// True if `order` visits each of 0..n-1 exactly once.
bool isPermutation(const std::vector<std::size_t>& order, std::size_t n);

}  // namespace swap::tsp
