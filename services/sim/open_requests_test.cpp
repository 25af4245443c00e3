#include "sim/open_requests.hpp"

#include <gtest/gtest.h>

namespace swap::sim {
namespace {

TEST(OpenRequests, AResultClosesItsRequest) {
  OpenRequests open;
  open.requested(1);
  open.requested(2);
  EXPECT_EQ(open.size(), 2u);
  open.answered(1);
  EXPECT_EQ(open.size(), 1u);
  open.answered(2);
  EXPECT_TRUE(open.empty());
}

// The planner answered before the simulator saw the request (seen in CI: the clock then waited
// out the whole planning timeout).
TEST(OpenRequests, AResultThatOvertookItsRequestIsNotWaitedFor) {
  OpenRequests open;
  open.answered(7);
  EXPECT_TRUE(open.empty());
  open.requested(7);
  EXPECT_TRUE(open.empty());
  open.requested(7);  // only once: a repeat of the request is waited for again
  EXPECT_FALSE(open.empty());
}

TEST(OpenRequests, ResultsOfRequestsNeverSeenAreForgottenLowestIdFirst) {
  OpenRequests open;
  for (std::uint64_t id = 1; id <= 1000; ++id) open.answered(id);  // e.g. a hostile stream
  open.requested(1);  // long forgotten: waited for
  EXPECT_EQ(open.size(), 1u);
  open.requested(1000);  // recent: its result is known
  EXPECT_EQ(open.size(), 1u);
}

}  // namespace
}  // namespace swap::sim
