// The only translation unit that includes CGAL (heavy: ~16 s, ~1 GB to compile).
//
// Two clashes with our top-level `namespace swap`, hence the unusual include order:
//  - gmpxx.h declares a global function template ::swap, which cannot coexist with a global
//    namespace of that name. The Epick kernel does not need GMPXX (CGAL wraps GMP itself), so
//    drop CGAL_USE_GMPXX, which CGAL's CMake config adds when libgmpxx is installed.
//  - boost/core/swap.hpp calls an unqualified swap(); if namespace swap is already declared the
//    call is ambiguous. Third-party headers therefore come before our own header here.
#undef CGAL_USE_GMPXX
// clang-format off
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/exceptions.h>
#include <CGAL/jet_smooth_point_set.h>

#include "meshing/afsr_reconstructor.hpp"
// clang-format on

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iterator>
#include <limits>
#include <new>
#include <stdexcept>
#include <utility>

namespace swap::meshing {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Advancing_front_surface_reconstruction_vertex_base_3<Kernel>;
using CellBase = CGAL::Advancing_front_surface_reconstruction_cell_base_3<Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
using Point = Kernel::Point_3;

// AFSR priority: the usual smallest Delaunay-sphere radius, but facets with an edge longer than
// the bound get infinity, which CGAL treats as "never use this facet" (see the CGAL manual's
// perimeter example). Without this, AFSR happily closes unobserved sides with huge triangles.
struct EdgeBoundedPriority {
  double max_edge_squared = 0.0;  // <= 0: unbounded

  template <typename AdvancingFront, typename CellHandle>
  double operator()(const AdvancingFront& front, CellHandle& cell, const int& index) const {
    if (max_edge_squared > 0.0) {
      const Point& a = cell->vertex((index + 1) % 4)->point();
      const Point& b = cell->vertex((index + 2) % 4)->point();
      const Point& c = cell->vertex((index + 3) % 4)->point();
      if (CGAL::squared_distance(a, b) > max_edge_squared || CGAL::squared_distance(b, c) > max_edge_squared ||
          CGAL::squared_distance(c, a) > max_edge_squared) {
        return front.infinity();
      }
    }
    return front.smallest_radius_delaunay_sphere(cell, index);
  }
};

using Reconstruction = CGAL::Advancing_front_surface_reconstruction<Delaunay, EdgeBoundedPriority>;

// The point spacing of a cloud: the 90th percentile over the points of the distance to the
// nearest neighbour (always joined to it by a Delaunay edge). A high quantile, because real scans
// are sampled unevenly and their sparser regions are surface too.
double pointSpacing(const Delaunay& delaunay, std::size_t points) {
  // One pass over the finite edges (about 7 per vertex), keeping each vertex's shortest; vertices
  // carry their input index as id.
  std::vector<double> shortest(points, std::numeric_limits<double>::infinity());
  for (auto e = delaunay.finite_edges_begin(); e != delaunay.finite_edges_end(); ++e) {
    const auto a = e->first->vertex(e->second), b = e->first->vertex(e->third);
    const double squared = CGAL::to_double(CGAL::squared_distance(a->point(), b->point()));
    shortest[a->id()] = std::min(shortest[a->id()], squared);
    shortest[b->id()] = std::min(shortest[b->id()], squared);
  }
  // Duplicates of a point are one vertex: the others keep infinity and are left out.
  const auto end = std::remove_if(shortest.begin(), shortest.end(), [](double d) { return !std::isfinite(d); });
  if (end == shortest.begin()) return 0.0;
  auto at = shortest.begin() + (end - shortest.begin()) * 9 / 10;
  std::nth_element(shortest.begin(), at, end);
  return std::sqrt(*at);
}

ReconstructionResult failure(ReconstructionStatus status, std::string diagnostic) {
  ReconstructionResult result;
  result.status = status;
  result.diagnostic = std::move(diagnostic);
  return result;
}

}  // namespace

const char* toString(ReconstructionStatus status) {
  switch (status) {
    case ReconstructionStatus::kOk: return "ok";
    case ReconstructionStatus::kTooFewPoints: return "too_few_points";
    case ReconstructionStatus::kNonFinite: return "non_finite_input";
    case ReconstructionStatus::kCollinear: return "collinear";
    case ReconstructionStatus::kCoplanar: return "coplanar";
    case ReconstructionStatus::kNoSurface: return "no_surface";
    case ReconstructionStatus::kBackendError: return "backend_error";
  }
  return "unknown";
}

void validate(const AfsrParams& params) {
  if (!(params.radius_ratio_bound > 0.0) || !std::isfinite(params.radius_ratio_bound)) {
    throw std::invalid_argument("AfsrParams.radius_ratio_bound must be finite and > 0");
  }
  if (!(params.beta_rad > 0.0 && params.beta_rad < M_PI / 2)) {
    throw std::invalid_argument("AfsrParams.beta_rad must be in (0, pi/2)");
  }
  if (!std::isfinite(params.max_edge_length_m)) {
    throw std::invalid_argument("AfsrParams.max_edge_length_m must be finite (<= 0 disables it)");
  }
  if (!std::isfinite(params.max_edge_spacing_factor)) {
    throw std::invalid_argument("AfsrParams.max_edge_spacing_factor must be finite (<= 0 disables it)");
  }
  if (params.min_points < 4) throw std::invalid_argument("AfsrParams.min_points must be >= 4");
}

std::vector<Eigen::Vector3f> jetSmooth(const std::vector<Eigen::Vector3f>& points, int neighbours) {
  if (neighbours <= 0 || points.size() <= static_cast<std::size_t>(neighbours)) return points;
  std::vector<Point> cgal_points;
  cgal_points.reserve(points.size());
  for (const auto& p : points) cgal_points.emplace_back(p.x(), p.y(), p.z());
  try {
    CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(cgal_points, static_cast<unsigned int>(neighbours));
  } catch (const std::exception&) {  // CGAL's precondition failures and bad_alloc: keep the points
    return points;
  }
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f q(float(cgal_points[i].x()), float(cgal_points[i].y()), float(cgal_points[i].z()));
    out.push_back(q.allFinite() ? q : points[i]);  // a degenerate fit (collinear neighbours) stays put
  }
  return out;
}

ReconstructionResult reconstructSurface(const std::vector<Eigen::Vector3f>& points, const AfsrParams& params) {
  validate(params);
  if (points.size() < params.min_points) {
    return failure(ReconstructionStatus::kTooFewPoints,
                   "need at least " + std::to_string(params.min_points) + " points, got " +
                       std::to_string(points.size()));
  }
  std::vector<std::pair<Point, std::size_t>> indexed;
  indexed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) {
      return failure(ReconstructionStatus::kNonFinite, "point " + std::to_string(i) + " is not finite");
    }
    indexed.emplace_back(Point(p.x(), p.y(), p.z()), i);
  }

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  try {
    Delaunay delaunay(indexed.begin(), indexed.end());
    const auto delaunay_done = Clock::now();
    if (delaunay.number_of_vertices() < params.min_points) {
      return failure(ReconstructionStatus::kTooFewPoints,
                     "only " + std::to_string(delaunay.number_of_vertices()) + " distinct points");
    }
    // Exact predicates make the dimension exact: noisy-but-flat data is 3-D and meshes fine.
    if (delaunay.dimension() < 2) {
      return failure(ReconstructionStatus::kCollinear, "all points lie on one line");
    }
    if (delaunay.dimension() == 2) {
      return failure(ReconstructionStatus::kCoplanar, "all points lie exactly on one plane");
    }
    ReconstructionResult result;
    result.point_spacing_m = pointSpacing(delaunay, points.size());
    result.edge_bound_m = std::max(params.max_edge_length_m, params.max_edge_spacing_factor * result.point_spacing_m);
    EdgeBoundedPriority priority;
    priority.max_edge_squared = result.edge_bound_m > 0.0 ? result.edge_bound_m * result.edge_bound_m : 0.0;
    Reconstruction reconstruction(delaunay, priority);
    reconstruction.run(params.radius_ratio_bound, params.beta_rad);

    result.delaunay_ms = std::chrono::duration<double, std::milli>(delaunay_done - start).count();
    result.afsr_ms = std::chrono::duration<double, std::milli>(Clock::now() - delaunay_done).count();
    const auto& surface = reconstruction.triangulation_data_structure_2();
    for (auto face = surface.faces_begin(); face != surface.faces_end(); ++face) {
      if (!face->is_on_surface()) continue;
      result.faces.push_back({static_cast<std::uint32_t>(face->vertex(0)->vertex_3()->id()),
                              static_cast<std::uint32_t>(face->vertex(1)->vertex_3()->id()),
                              static_cast<std::uint32_t>(face->vertex(2)->vertex_3()->id())});
    }
    if (result.faces.empty()) {
      return failure(ReconstructionStatus::kNoSurface,
                     "AFSR selected no facet (point spacing " + std::to_string(result.point_spacing_m) +
                         " m, edge bound " + std::to_string(result.edge_bound_m) + " m)");
    }
    result.status = ReconstructionStatus::kOk;
    return result;
  } catch (const CGAL::Failure_exception& e) {
    return failure(ReconstructionStatus::kBackendError, std::string("CGAL failure: ") + e.what());
  } catch (const std::bad_alloc&) {
    return failure(ReconstructionStatus::kBackendError, "out of memory during reconstruction");
  } catch (const std::exception& e) {
    return failure(ReconstructionStatus::kBackendError, std::string("reconstruction error: ") + e.what());
  }
}

}  // namespace swap::meshing
