#include "supervisor/timeline.hpp"

#include <gtest/gtest.h>

namespace swap::supervisor {
namespace {

TEST(Timeline, RecordsChangesOnlyAndDropsTheOldestBeyondItsBound) {
  Timeline t;
  EXPECT_FALSE(t.record(0, Mode::kIdle, 0, "boot", 3));
  EXPECT_TRUE(t.entries().empty()) << "an idle mission records nothing until it starts";
  t.record(1, Mode::kExploration, 0, "start", 3);
  t.record(2, Mode::kExploration, 0, "again", 3);
  t.record(3, Mode::kInspection, 4, "semantic 4", 3);
  t.record(4, Mode::kInspection, 5, "semantic 5", 3);
  ASSERT_EQ(t.entries().size(), 3u);
  EXPECT_TRUE(t.record(5, Mode::kReturnHome, 0, "home", 3));
  ASSERT_EQ(t.entries().size(), 3u);
  EXPECT_EQ(t.entries().front().semantic, 4);
  EXPECT_EQ(t.entries().back().reason, "home");
}

}  // namespace
}  // namespace swap::supervisor
