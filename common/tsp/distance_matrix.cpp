#include "tsp/distance_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swap::tsp {
namespace {

std::string pairName(std::size_t i, std::size_t j) { return "(" + std::to_string(i) + ", " + std::to_string(j) + ")"; }

void checkSize(std::size_t n) {
  if (n > DistanceMatrix::kMaxNodes) {
    throw std::invalid_argument("DistanceMatrix: n = " + std::to_string(n) + " exceeds the limit of " +
                                std::to_string(DistanceMatrix::kMaxNodes) + " nodes");
  }
}

void checkTolerance(double tol) {
  if (!std::isfinite(tol) || tol < 0.0) {
    throw std::invalid_argument("DistanceMatrix: symmetry_tolerance must be finite and >= 0");
  }
}

void checkEntry(double v, std::size_t i, std::size_t j) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument("DistanceMatrix: distance " + pairName(i, j) + " is not finite");
  }
  if (v < 0.0) {
    throw std::invalid_argument("DistanceMatrix: distance " + pairName(i, j) + " = " + std::to_string(v) +
                                " is negative");
  }
}

}  // namespace

DistanceMatrix::DistanceMatrix(std::size_t n, std::vector<double> row_major, double symmetry_tolerance)
    : n_(n), d_(std::move(row_major)) {
  checkSize(n);
  checkTolerance(symmetry_tolerance);
  if (d_.size() != n * n) {
    throw std::invalid_argument("DistanceMatrix: expected " + std::to_string(n * n) +
                                " values for n = " + std::to_string(n) + ", got " + std::to_string(d_.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    d_[i * n + i] = 0.0;
    for (std::size_t j = i + 1; j < n; ++j) {
      const double a = d_[i * n + j];
      const double b = d_[j * n + i];
      checkEntry(a, i, j);
      checkEntry(b, j, i);
      const double scale = std::max({1.0, a, b});
      if (std::abs(a - b) > symmetry_tolerance * scale) {
        throw std::invalid_argument("DistanceMatrix: asymmetric distances d" + pairName(i, j) + " = " +
                                    std::to_string(a) + " but d" + pairName(j, i) + " = " + std::to_string(b));
      }
      d_[j * n + i] = a;  // exact symmetry, so move gains cancel exactly
      max_ = std::max(max_, a);
    }
  }
}

DistanceMatrix DistanceMatrix::fromFunction(std::size_t n,
                                            const std::function<double(std::size_t, std::size_t)>& distance,
                                            double symmetry_tolerance) {
  checkSize(n);
  if (!distance) throw std::invalid_argument("DistanceMatrix::fromFunction: empty distance callback");
  std::vector<double> values(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i != j) values[i * n + j] = distance(i, j);
    }
  }
  return DistanceMatrix(n, std::move(values), symmetry_tolerance);
}

DistanceMatrix DistanceMatrix::fromPoints(const std::vector<std::array<double, 3>>& points) {
  const std::size_t n = points.size();
  checkSize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (double c : points[i]) {
      if (!std::isfinite(c)) {
        throw std::invalid_argument("DistanceMatrix::fromPoints: point " + std::to_string(i) +
                                    " has a non-finite coordinate");
      }
    }
  }
  std::vector<double> values(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = points[i][0] - points[j][0];
      const double dy = points[i][1] - points[j][1];
      const double dz = points[i][2] - points[j][2];
      values[i * n + j] = values[j * n + i] = std::sqrt(dx * dx + dy * dy + dz * dz);
    }
  }
  return DistanceMatrix(n, std::move(values), 0.0);
}

double DistanceMatrix::at(std::size_t i, std::size_t j) const {
  if (i >= n_ || j >= n_) {
    throw std::out_of_range("DistanceMatrix::at: index " + pairName(i, j) +
                            " out of range for n = " + std::to_string(n_));
  }
  return d_[i * n_ + j];
}

bool isPermutation(const std::vector<std::size_t>& order, std::size_t n) {
  if (order.size() != n) return false;
  std::vector<char> seen(n, 0);
  for (std::size_t v : order) {
    if (v >= n || seen[v]) return false;
    seen[v] = 1;
  }
  return true;
}

namespace {
double sumEdges(const DistanceMatrix& d, const std::vector<std::size_t>& order, bool closed) {
  for (std::size_t v : order) {
    if (v >= d.size()) {
      throw std::invalid_argument("tour length: node " + std::to_string(v) +
                                  " out of range for n = " + std::to_string(d.size()));
    }
  }
  double total = 0.0;
  for (std::size_t k = 1; k < order.size(); ++k) total += d(order[k - 1], order[k]);
  if (closed && order.size() > 1) total += d(order.back(), order.front());
  return total;
}
}  // namespace

double tourLength(const DistanceMatrix& d, const std::vector<std::size_t>& order) { return sumEdges(d, order, true); }

double pathLength(const DistanceMatrix& d, const std::vector<std::size_t>& order) { return sumEdges(d, order, false); }

}  // namespace swap::tsp
