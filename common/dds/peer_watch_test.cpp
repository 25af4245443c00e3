#include "dds/peer_watch.hpp"

#include <gtest/gtest.h>

namespace swap::dds {
namespace {

using Heard = std::vector<std::string>;

PeerWatch started(double grace = 15.0) {
  PeerWatch w("swap_planner", {grace, 2.0});
  w.start(0.0);
  return w;
}

// Each peer beats every 0.5 s from `from` to `to`, listing `heard`.
void beats(PeerWatch& w, const std::string& writer, const std::string& service, const Heard& heard, double from,
           double to) {
  for (double t = from; t <= to + 1e-9; t += 0.5) w.heartbeat(writer, service, heard, t);
}

TEST(PeerWatch, PeersThatHearEachOtherAreWhole) {
  auto w = started();
  w.writerMatched("g1", "CN=mapping", 1.0);
  w.writerMatched("g2", "CN=supervisor", 1.0);
  beats(w, "g1", "swap_mapping", {"swap_planner", "swap_supervisor"}, 1.0, 60.0);
  beats(w, "g2", "swap_supervisor", {"swap_mapping", "swap_planner"}, 1.0, 60.0);
  EXPECT_FALSE(w.broken(60.0));
  EXPECT_TRUE(w.whole(60.0));
  EXPECT_EQ(w.heard(60.0), (Heard{"swap_mapping", "swap_supervisor"}));
}

TEST(PeerWatch, OneSilentWriterAmongServicesThatDeliverRestartsNothing) {
  // An authorised participant that matches a heartbeat writer and never writes (or writes only
  // what the reader refuses) must not make every service restart.
  auto w = started();
  w.writerMatched("g1", "CN=mapping", 1.0);
  w.writerMatched("bad", "CN=ground", 1.0);
  beats(w, "g1", "swap_mapping", {"swap_planner"}, 1.0, 60.0);
  EXPECT_FALSE(w.broken(60.0));
}

TEST(PeerWatch, MatchedWritersNoneOfWhichDeliversAreBrokenAfterTheGrace) {
  auto w = started();
  w.writerMatched("g1", "CN=mapping", 2.0);
  EXPECT_FALSE(w.broken(16.9));
  EXPECT_FALSE(w.whole(16.9));
  const auto b = w.broken(17.1);
  ASSERT_TRUE(b);
  EXPECT_NE(b->why.find("CN=mapping"), std::string::npos) << b->why;
  EXPECT_NEAR(b->silent_s, 15.1, 1e-9);
  w.writerUnmatched("g1");  // the peer left: nothing silent any more
  EXPECT_FALSE(w.broken(30.0));
}

TEST(PeerWatch, APeerThatNeverListsThisServiceIsBroken) {
  auto w = started();
  beats(w, "g2", "swap_supervisor", {"swap_mapping"}, 1.0, 20.0);
  const auto b = w.broken(20.0);
  ASSERT_TRUE(b);
  EXPECT_NE(b->why.find("swap_supervisor hears swap_mapping but never this service"), std::string::npos) << b->why;
}

TEST(PeerWatch, AServiceOthersHearButThisOneNeverDoesIsBroken) {
  auto w = started();
  beats(w, "g2", "swap_supervisor", {"swap_mapping", "swap_planner"}, 1.0, 20.0);
  const auto b = w.broken(20.0);
  ASSERT_TRUE(b);
  EXPECT_NE(b->why.find("swap_mapping is heard by swap_supervisor but never here"), std::string::npos) << b->why;
}

TEST(PeerWatch, APeerThatFallsSilentLaterIsNoRace) {
  // A hung peer (heartbeat withheld, SIGSTOP) or one that stopped: it was heard, so no restart
  // here would help, and none is asked for.
  auto w = started();
  w.writerMatched("g1", "CN=mapping", 1.0);
  beats(w, "g1", "swap_mapping", {"swap_planner"}, 1.0, 5.0);
  beats(w, "g2", "swap_supervisor", {"swap_planner", "swap_mapping"}, 1.0, 5.0);
  beats(w, "g2", "swap_supervisor", {"swap_planner"}, 5.5, 100.0);  // the supervisor no longer hears mapping
  EXPECT_FALSE(w.broken(100.0));
  EXPECT_EQ(w.heard(100.0), (Heard{"swap_supervisor"}));
}

TEST(PeerWatch, NothingIsSilentBeforeThisServiceBeats) {
  PeerWatch w("swap_planner", {15.0, 2.0});
  w.writerMatched("g1", "CN=mapping", 0.0);
  beats(w, "g2", "swap_supervisor", {"swap_mapping"}, 0.0, 40.0);
  EXPECT_FALSE(w.broken(40.0));  // still constructing its node: it has not beaten yet
  w.start(40.0);
  EXPECT_FALSE(w.broken(54.0));
  EXPECT_TRUE(w.broken(56.0));
}

TEST(PeerWatch, AServiceListedOnlyByAPeerThatStoppedIsNoSilence) {
  auto w = started();
  beats(w, "g2", "swap_supervisor", {"swap_planner", "swap_mapping"}, 1.0, 5.0);
  EXPECT_FALSE(w.broken(30.0));  // the supervisor's last beat is 25 s old: it lists nobody now
}

TEST(PeerWatch, ItsOwnHeartbeatIsNotAPeer) {
  auto w = started();
  beats(w, "own", "swap_planner", {"swap_mapping"}, 1.0, 30.0);
  EXPECT_TRUE(w.heard(30.0).empty());
  EXPECT_FALSE(w.broken(30.0));
  EXPECT_FALSE(w.whole(30.0));  // alone
}

TEST(PeerWatch, AnotherInstanceOfThisServiceDeliversButIsNoPeer) {
  auto w = started();
  w.writerMatched("g9", "CN=planner", 1.0);  // a second planner (two ground stations, say)
  beats(w, "g9", "swap_planner", {"swap_mapping"}, 1.0, 30.0);
  EXPECT_FALSE(w.broken(30.0));
  EXPECT_TRUE(w.heard(30.0).empty());
}

}  // namespace
}  // namespace swap::dds
