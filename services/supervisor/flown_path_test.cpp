#include "supervisor/flown_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swap::supervisor {
namespace {

TEST(FlownPath, KeepsAPoseEveryHalfMetreAndCutsLoopsFromTheWayHome) {
  FlownPath p;
  EXPECT_TRUE(p.add({0, 0, 1}));
  EXPECT_FALSE(p.add({0.3, 0, 1})) << "within 0.5 m of the last one kept";
  EXPECT_FALSE(p.add({NAN, 0, 1}));
  for (const auto& [x, y] : {std::pair{1.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 0.1}})
    EXPECT_TRUE(p.add({x, y, 1}));
  EXPECT_EQ(p.flown().size(), 6u);
  // (1, 0.1) came back within 0.5 m of (1, 0): the loop through (2, 0), (2, 1), (1, 1) is cut.
  const auto home = p.retraceHome();
  ASSERT_EQ(home.size(), 2u);
  EXPECT_DOUBLE_EQ(home.front().x, 1.0);
  EXPECT_DOUBLE_EQ(home.back().x, 0.0);
  EXPECT_DOUBLE_EQ(p.retraceLength(), 1.0);
}

}  // namespace
}  // namespace swap::supervisor
