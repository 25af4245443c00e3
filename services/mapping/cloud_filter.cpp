#include "mapping/cloud_filter.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

namespace swap::mapping {
namespace {

bool isFinite(const octomap::point3d& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

}  // namespace

const char* toString(CloudVerdict v) {
  switch (v) {
    case CloudVerdict::kAccepted: return "accepted";
    case CloudVerdict::kEmpty: return "empty";
    case CloudVerdict::kTooManyPoints: return "too_many_points";
    case CloudVerdict::kSizeMismatch: return "size_mismatch";
    case CloudVerdict::kOriginNotFinite: return "origin_not_finite";
    case CloudVerdict::kOriginOutOfBounds: return "origin_out_of_bounds";
    case CloudVerdict::kNoUsablePoints: return "no_usable_points";
  }
  return "invalid";
}

const char* toString(StampVerdict v) {
  switch (v) {
    case StampVerdict::kAccepted: return "accepted";
    case StampVerdict::kStale: return "stale";
    case StampVerdict::kOutOfOrder: return "out_of_order";
    case StampVerdict::kDuplicate: return "duplicate";
    case StampVerdict::kFromFuture: return "from_future";
  }
  return "invalid";
}

void FilterParams::validate() const {
  core::ParamCheck check;
  std::string inverted;  // the first axis where max does not exceed min
  for (int i = 0; i < 3; ++i) {
    check.range("bounds.min", bounds.min(i), {-1e5, 1e5}).range("bounds.max", bounds.max(i), {-1e5, 1e5});
    if (!(bounds.max(i) > bounds.min(i)) && inverted.empty()) {
      std::ostringstream msg;
      msg << "bounds.max must exceed bounds.min on every axis (axis " << i << ": min " << bounds.min(i) << ", max "
          << bounds.max(i) << ")";
      inverted = msg.str();
    }
  }
  check.rule("bounds", inverted.empty(), inverted)
      .range("max_range", max_range_m, {0.1, 1000})
      .range("min_range", min_range_m, {0, 100})
      .rule("min_range", min_range_m < max_range_m, "must be < max_range")
      .range("max_points", static_cast<double>(max_points), {1, 1 << 24})
      .done();
}

CloudFilter::CloudFilter(FilterParams params) : params_(std::move(params)) { params_.validate(); }

FilterReport CloudFilter::filter(const RawCloud& cloud, ValidatedCloud& out) const {
  out = ValidatedCloud{};
  FilterReport report;
  const size_t n = cloud.points.size();
  report.input_points = n;

  if (n == 0) {
    report.verdict = CloudVerdict::kEmpty;
    return report;
  }
  if (n > params_.max_points) {
    report.verdict = CloudVerdict::kTooManyPoints;
    return report;
  }
  if ((!cloud.flags.empty() && cloud.flags.size() != n) ||
      (!cloud.semantic_ids.empty() && cloud.semantic_ids.size() != n)) {
    report.verdict = CloudVerdict::kSizeMismatch;
    return report;
  }
  if (!isFinite(cloud.origin)) {
    report.verdict = CloudVerdict::kOriginNotFinite;
    return report;
  }
  if (!params_.bounds.contains(cloud.origin)) {
    report.verdict = CloudVerdict::kOriginOutOfBounds;
    return report;
  }

  out.origin = cloud.origin;
  out.hits.reserve(n);
  out.hit_semantic_ids.reserve(n);
  const float max_range_f = static_cast<float>(params_.max_range_m);
  for (size_t i = 0; i < n; ++i) {
    const octomap::point3d& p = cloud.points[i];
    const uint8_t flag = cloud.flags.empty() ? uint8_t(kPointHit) : cloud.flags[i];
    if (flag != kPointHit && flag != kPointNoReturn) {
      ++report.dropped_invalid_flag;
      continue;
    }
    if (!isFinite(p)) {
      ++report.dropped_non_finite;
      continue;
    }
    const octomap::point3d delta = p - cloud.origin;
    // Same expression as OcTree::computeUpdate, so the max-range decision matches stock bit for bit.
    const double length = delta.norm();
    if (!(length > 0.0) || !std::isfinite(length)) {
      // Zero, or overflowed while squaring a huge but finite coordinate: no usable direction.
      if (length == 0.0) {
        ++report.dropped_zero_length;
      } else {
        ++report.dropped_non_finite;
      }
      continue;
    }
    if (flag == kPointHit && length <= params_.max_range_m) {
      if (length < params_.min_range_m) {
        ++report.dropped_below_min_range;
        continue;
      }
      if (!params_.bounds.contains(p)) ++report.hits_outside_bounds;
      out.hits.push_back(p);
      out.hit_semantic_ids.push_back(cloud.semantic_ids.empty() ? 0 : cloud.semantic_ids[i]);
      ++report.hits;
      continue;
    }
    // No return, or a hit beyond max range: stock OctoMap clears free space up to max range only.
    if (flag == kPointHit) ++report.hits_beyond_max_range;
    const octomap::point3d end = cloud.origin + delta.normalized() * max_range_f;
    if (!isFinite(end)) {
      ++report.dropped_non_finite;
      continue;
    }
    out.max_range_ends.push_back(end);
    ++report.max_range_rays;
  }
  report.verdict = out.rayCount() > 0 ? CloudVerdict::kAccepted : CloudVerdict::kNoUsablePoints;
  if (!report.accepted()) out = ValidatedCloud{};
  return report;
}

void StampGateParams::validate() const {
  // Kept in nanoseconds, read in seconds (stamps.*_s): checked in seconds.
  constexpr double kNsPerS = 1e9;
  core::ParamCheck()
      .range("max_age_s", static_cast<double>(max_age_ns) / kNsPerS, {0.001, 1e6})
      .range("reorder_tolerance_s", static_cast<double>(reorder_tolerance_ns) / kNsPerS, {0, 1e3})
      .range("max_future_s", static_cast<double>(max_future_ns) / kNsPerS, {0, 1e3})
      .done();
}

StampGate::StampGate(StampGateParams params) : params_(params) { params_.validate(); }

StampVerdict StampGate::check(int64_t stamp_ns, int64_t now_ns) {
  // Differences in __int128-free form: compare in a way that cannot overflow for any int64 pair.
  const auto older_than = [](int64_t a, int64_t b, int64_t margin) {  // a < b - margin
    return a < b && static_cast<uint64_t>(b) - static_cast<uint64_t>(a) > static_cast<uint64_t>(margin);
  };
  if (older_than(now_ns, stamp_ns, params_.max_future_ns)) return StampVerdict::kFromFuture;
  if (older_than(stamp_ns, now_ns, params_.max_age_ns)) return StampVerdict::kStale;
  if (newest_) {
    if (stamp_ns == *newest_) return StampVerdict::kDuplicate;
    if (older_than(stamp_ns, *newest_, params_.reorder_tolerance_ns)) return StampVerdict::kOutOfOrder;
  }
  if (!newest_ || stamp_ns > *newest_) newest_ = stamp_ns;
  return StampVerdict::kAccepted;
}

}  // namespace swap::mapping
