#include "core/clock.hpp"

#include <gtest/gtest.h>

#include <thread>

using namespace swap::core;

TEST(ManualClock, NeverGoesBackAndBecomesValid) {
  ManualClock clock;
  EXPECT_FALSE(clock.valid());
  EXPECT_TRUE(clock.set(100));
  EXPECT_TRUE(clock.valid());
  EXPECT_FALSE(clock.set(50));
  EXPECT_EQ(clock.now(), 100u);
  clock.advance(5);
  EXPECT_EQ(clock.now(), 105u);
}

TEST(ManualClock, SleeperWakesWhenTimeIsReached) {
  ManualClock clock;
  clock.set(0);
  bool reached = false;
  std::thread sleeper([&] { reached = clock.sleepUntil(secondsToNs(2)); });
  clock.set(secondsToNs(1));
  clock.set(secondsToNs(2));
  sleeper.join();
  EXPECT_TRUE(reached);
}

TEST(ManualClock, WakeupReleasesSleeperEarly) {
  ManualClock clock;
  clock.set(0);
  bool reached = true;
  std::thread sleeper([&] { reached = clock.sleepUntil(secondsToNs(100)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  clock.wakeup();
  sleeper.join();
  EXPECT_FALSE(reached);
}

TEST(WallClock, SleepsRoughlyAsLongAsAsked) {
  WallClock clock;
  const auto start = clock.now();
  EXPECT_TRUE(clock.sleepUntil(start + 20'000'000));
  EXPECT_GE(clock.now() - start, 20'000'000u);
}
