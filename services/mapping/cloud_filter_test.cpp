#include "mapping/cloud_filter.hpp"

#include "mapping/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swap::mapping {
namespace {

using octomap::point3d;

FilterParams params() {
  FilterParams p;
  p.bounds = Bounds{point3d(-10, -10, -2), point3d(10, 10, 8)};
  p.max_range_m = 20.0;
  p.min_range_m = 0.3;
  p.max_points = 100;
  return p;
}

RawCloud cloudAt(point3d origin, std::vector<point3d> points) {
  RawCloud c;
  c.origin = origin;
  c.points = std::move(points);
  return c;
}

/// Filters and integrates; returns the number of tree nodes afterwards.
size_t filterAndIntegrate(const RawCloud& raw, FilterReport& report) {
  octomap::OcTree tree(0.2);
  Integrator integrator(tree, params().bounds);
  ValidatedCloud cloud;
  report = CloudFilter(params()).filter(raw, cloud);
  integrator.integrate(cloud);
  return tree.size();
}

TEST(CloudFilter, RejectsEmptyCloud) {
  FilterReport r;
  EXPECT_EQ(filterAndIntegrate(cloudAt(point3d(0, 0, 1), {}), r), 0u);
  EXPECT_EQ(r.verdict, CloudVerdict::kEmpty);
}

TEST(CloudFilter, RejectsCloudOverCap) {
  FilterReport r;
  EXPECT_EQ(filterAndIntegrate(cloudAt(point3d(0, 0, 1), std::vector<point3d>(101, point3d(1, 0, 1))), r), 0u);
  EXPECT_EQ(r.verdict, CloudVerdict::kTooManyPoints);
  EXPECT_EQ(r.input_points, 101u);
}

TEST(CloudFilter, RejectsSizeMismatch) {
  RawCloud c = cloudAt(point3d(0, 0, 1), {point3d(1, 0, 1), point3d(2, 0, 1)});
  c.flags = {kPointHit};
  FilterReport r;
  EXPECT_EQ(filterAndIntegrate(c, r), 0u);
  EXPECT_EQ(r.verdict, CloudVerdict::kSizeMismatch);
  c.flags.clear();
  c.semantic_ids = {1, 2, 3};
  EXPECT_EQ(filterAndIntegrate(c, r), 0u);
  EXPECT_EQ(r.verdict, CloudVerdict::kSizeMismatch);
}

TEST(CloudFilter, RejectsNonFiniteOrigin) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (const point3d& o : {point3d(nan, 0, 1), point3d(0, inf, 1), point3d(0, 0, -inf)}) {
    FilterReport r;
    EXPECT_EQ(filterAndIntegrate(cloudAt(o, {point3d(1, 0, 1)}), r), 0u);
    EXPECT_EQ(r.verdict, CloudVerdict::kOriginNotFinite);
  }
}

TEST(CloudFilter, RejectsOriginOutsideBounds) {
  FilterReport r;
  EXPECT_EQ(filterAndIntegrate(cloudAt(point3d(0, 0, 9), {point3d(1, 0, 1)}), r), 0u);
  EXPECT_EQ(r.verdict, CloudVerdict::kOriginOutOfBounds);
}

TEST(CloudFilter, CountsEachDroppedPointClass) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const point3d o(0, 0, 1);
  RawCloud c = cloudAt(o, {
                              point3d(5, 0, 1),        // hit
                              point3d(nan, 0, 1),      // non-finite
                              point3d(0, inf, 1),      // non-finite
                              point3d(3e38f, 3e38f, 0),// finite, length overflows: non-finite
                              o,                       // zero length
                              point3d(0.1f, 0, 1),     // below min range
                              point3d(30, 0, 1),       // hit beyond max range -> max-range ray
                              point3d(0, 2, 1),        // no-return -> max-range ray
                              point3d(0, 0, 1.5f),     // invalid flag
                              point3d(9.5f, 9.5f, 12), // hit outside bounds (within range): clipped ray
                          });
  c.flags = {kPointHit, kPointHit, kPointHit, kPointHit, kPointHit, kPointHit, kPointHit, kPointNoReturn, 7, kPointHit};
  ValidatedCloud out;
  const FilterReport r = CloudFilter(params()).filter(c, out);
  ASSERT_TRUE(r.accepted());
  EXPECT_EQ(r.hits, 2u);
  EXPECT_EQ(r.hits_outside_bounds, 1u);
  EXPECT_EQ(r.max_range_rays, 2u);
  EXPECT_EQ(r.hits_beyond_max_range, 1u);
  EXPECT_EQ(r.dropped_non_finite, 3u);
  EXPECT_EQ(r.dropped_zero_length, 1u);
  EXPECT_EQ(r.dropped_below_min_range, 1u);
  EXPECT_EQ(r.dropped_invalid_flag, 1u);
  EXPECT_EQ(r.input_points, r.hits + r.max_range_rays + r.dropped());
  ASSERT_EQ(out.max_range_ends.size(), 2u);
  for (const point3d& e : out.max_range_ends) EXPECT_NEAR((e - o).norm(), 20.0, 1e-4);
  EXPECT_EQ(out.hits.size(), out.hit_semantic_ids.size());
}

TEST(CloudFilter, AllPointsDroppedLeavesMapUntouched) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  FilterReport r;
  EXPECT_EQ(filterAndIntegrate(cloudAt(point3d(0, 0, 1), {point3d(nan, 0, 0), point3d(0, 0, 1)}), r), 0u);
  EXPECT_EQ(r.verdict, CloudVerdict::kNoUsablePoints);
  EXPECT_EQ(r.dropped_non_finite, 1u);
  EXPECT_EQ(r.dropped_zero_length, 1u);
}

TEST(CloudFilter, CarriesSemanticIds) {
  RawCloud c = cloudAt(point3d(0, 0, 1), {point3d(2, 0, 1), point3d(3, 0, 1)});
  c.semantic_ids = {4, 5};
  ValidatedCloud out;
  ASSERT_TRUE(CloudFilter(params()).filter(c, out).accepted());
  EXPECT_EQ(out.hit_semantic_ids, (std::vector<int32_t>{4, 5}));
}

TEST(CloudFilter, InvalidParamsThrowNamingTheKey) {
  FilterParams p = params();
  p.max_range_m = -1;
  try {
    CloudFilter f(p);
    FAIL() << "expected core::ParamError";
  } catch (const core::ParamError& e) {
    EXPECT_EQ(e.key(), "max_range");  // the config's key
    EXPECT_EQ(e.problem(), "must be in [0.1, 1000] (got -1)");
  }
  p = params();
  p.bounds.min = point3d(5, 0, 0);
  p.bounds.max = point3d(0, 1, 1);
  EXPECT_THROW(CloudFilter{p}, core::ParamError);
  p = params();
  p.min_range_m = 25;
  EXPECT_THROW(CloudFilter{p}, core::ParamError);
}

TEST(StampGate, AcceptsInOrderAndRejectsBadStamps) {
  constexpr int64_t kMs = 1'000'000;  // [ns] the stale limit is at least a millisecond
  StampGateParams p;
  p.max_age_ns = 1000 * kMs;
  p.reorder_tolerance_ns = 50 * kMs;
  p.max_future_ns = 10 * kMs;
  StampGate gate(p);
  EXPECT_EQ(gate.check(10'000 * kMs, 10'100 * kMs), StampVerdict::kAccepted);
  EXPECT_EQ(gate.check(10'000 * kMs, 10'100 * kMs), StampVerdict::kDuplicate);
  EXPECT_EQ(gate.check(9'960 * kMs, 10'100 * kMs), StampVerdict::kAccepted);    // within reorder tolerance
  EXPECT_EQ(gate.check(9'900 * kMs, 10'100 * kMs), StampVerdict::kOutOfOrder);  // 100 ms older than newest
  EXPECT_EQ(gate.check(8'000 * kMs, 10'100 * kMs), StampVerdict::kStale);
  EXPECT_EQ(gate.check(10'200 * kMs, 10'100 * kMs), StampVerdict::kFromFuture);
  EXPECT_EQ(gate.check(10'105 * kMs, 10'100 * kMs), StampVerdict::kAccepted);  // within future tolerance
  EXPECT_EQ(*gate.newest(), 10'105 * kMs);
  gate.reset();
  EXPECT_EQ(gate.check(9'500 * kMs, 10'100 * kMs), StampVerdict::kAccepted);
}

TEST(StampGate, AnErrorNamesTheConfigKeyInSeconds) {
  StampGateParams p;
  p.max_age_ns = 500'000;  // read from stamps.max_age_s
  try {
    StampGate gate(p);
    FAIL() << "expected core::ParamError";
  } catch (const core::ParamError& e) {
    EXPECT_EQ(e.key(), "max_age_s");
    EXPECT_EQ(e.problem(), "must be in [0.001, 1e+06] (got 0.0005)");
  }
}

TEST(StampGate, ExtremeStampsDoNotOverflow) {
  StampGate gate;
  const int64_t lo = std::numeric_limits<int64_t>::min();
  const int64_t hi = std::numeric_limits<int64_t>::max();
  EXPECT_EQ(gate.check(lo, hi), StampVerdict::kStale);
  EXPECT_EQ(gate.check(hi, lo), StampVerdict::kFromFuture);
  EXPECT_THROW(StampGate(StampGateParams{0, 0, 0}), core::ParamError);
}

}  // namespace
}  // namespace swap::mapping
