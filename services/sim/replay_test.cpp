#include "sim/replay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace swap::sim {
namespace {

namespace fs = std::filesystem;

const std::string kSmallWorld = std::string(SWAP_SOURCE_DIR) + "/config/worlds/small_test.yaml";

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swap_replay_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST(PathCsv, FormatsAndErrors) {
  const PathFile a = parsePathCsv("x,y,z,yaw\n1, 2, 3, 0.5\n# comment\n\n4,5,6,7\n", "a.csv");
  EXPECT_FALSE(a.timed);
  ASSERT_EQ(a.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(a.poses[0].z, 3.0);
  EXPECT_NEAR(a.poses[1].yaw, 7.0 - 2 * M_PI, 1e-12);  // wrapped
  const PathFile b = parsePathCsv("0,1,2,3,0\n1.5,1,2,4,0\n", "b.csv");
  EXPECT_TRUE(b.timed);
  EXPECT_DOUBLE_EQ(b.times_s[1], 1.5);
  auto refuse = [](const std::string& text, const std::string& fragment) {
    try {
      parsePathCsv(text, "p.csv");
      FAIL() << text;
    } catch (const PathFileError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("p.csv"), std::string::npos) << e.what();
    }
  };
  refuse("", "no waypoints");
  refuse("x,y,z\n1,2,3\n", "header");
  refuse("1,2,3\n", "columns");
  refuse("1,2,3,4\n1,2,3\n", "line 2");
  refuse("1,2,nan,4\n", "not finite");
  refuse("1,2,abc,4\n", "not a number");
  refuse("t,x,y,z,yaw\n1,0,0,0,0\n1,1,0,0,0\n", "increase");
  refuse("x,y,z,pitch\n1,2,3,0\n", "header");
  refuse("x,y,z,yaw,pitch\n1,2,3,0,2.0\n", "pitch must be");
  const PathFile c = parsePathCsv("x,y,z,yaw,pitch\n1,2,3,0,-0.5\n4,5,6,0,0.25\n", "c.csv");
  EXPECT_FALSE(c.timed);
  ASSERT_EQ(c.camera_pitches.size(), 2u);
  EXPECT_DOUBLE_EQ(c.camera_pitches[1], 0.25);
  const PathFile d = parsePathCsv("t,x,y,z,yaw,pitch\n0,1,2,3,0,0\n1,1,2,3,0,-1\n", "d.csv");
  EXPECT_TRUE(d.timed);
  EXPECT_DOUBLE_EQ(d.camera_pitches[1], -1.0);
  EXPECT_TRUE(a.camera_pitches.empty());
}

TEST_F(ReplayTest, APitchColumnAimsTheGimbal) {
  // In front of the small world's first semantic (as FliesAPathAndWritesMetrics), looking at it
  // level and then tilted down steeply:
  // with a gimbal the pitch column changes what the camera sees; with a fixed camera it cannot.
  const std::string level = write("level.csv", "t,x,y,z,yaw,pitch\n0,-3,-1,2,0,0\n4,-3,1,2,0,0\n");
  const std::string down = write("down.csv", "t,x,y,z,yaw,pitch\n0,-3,-1,2,0,-1.2\n4,-3,1,2,0,-1.2\n");
  const auto coverage = [&](const std::string& path, const char* gimbal, const char* out) {
    return runReplay(parseReplayArgs({"--world", kSmallWorld, "--path", path, "--out", (dir_ / out).string(),
                                      "--gimbal", gimbal}))
        .coverage_fraction;
  };
  const double level_gimbal = coverage(level, "-90:30", "a"), down_gimbal = coverage(down, "-90:30", "b");
  const double down_fixed = coverage(down, "0:0", "c");
  EXPECT_GT(level_gimbal, 0.0);
  EXPECT_NE(down_gimbal, level_gimbal);
  EXPECT_DOUBLE_EQ(down_fixed, level_gimbal);  // a fixed camera is clamped level
}

TEST_F(ReplayTest, FliesAPathAndWritesMetrics) {
  // Along the small world's first semantic (see small_test.yaml) and back.
  const std::string path = write("p.csv",
                                 "x,y,z,yaw\n"
                                 "-3.0,-2.0,1.5,0\n"
                                 "-3.0,0.5,1.5,0\n"
                                 "-3.0,0.5,2.5,0\n"
                                 "-3.0,-2.0,2.5,0\n");
  ReplayOptions o = parseReplayArgs({"--world", kSmallWorld, "--path", path, "--out", (dir_ / "out").string(),
                                     "--camera-rate=4", "--seed", "3"});
  EXPECT_DOUBLE_EQ(o.camera.rate_hz, 4.0);
  EXPECT_EQ(o.seed, 3u);
  const ReplayResult r = runReplay(o);
  EXPECT_TRUE(r.completed);
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_FALSE(r.start_in_collision);
  EXPECT_GT(r.coverage_fraction, 0.0);
  EXPECT_LT(r.coverage_fraction, 1.0);
  EXPECT_GT(r.distance_m, 7.0);
  ASSERT_EQ(r.semantics.size(), 2u);
  EXPECT_GT(r.per_semantic.at(r.semantics[0].id).fraction(), r.per_semantic.at(r.semantics[1].id).fraction());

  const std::string csv = read(dir_ / "out" / "metrics.csv");
  EXPECT_EQ(csv.rfind("t,coverage_percent,distance_m,collisions\n", 0), 0u);
  const size_t rows = static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')) - 1;
  EXPECT_EQ(rows, r.camera_frames);
  EXPECT_NEAR(static_cast<double>(r.camera_frames), r.duration_s * 4.0 + 1.0, 2.0);
  const std::string json = read(dir_ / "out" / "summary.json");
  for (const char* key : {"\"coverage_percent\"", "\"distance_m\"", "\"collisions\"", "\"duration_s\"", "\"semantics\"",
                          "\"l_max_m\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST_F(ReplayTest, TimedTrajectoryIsFollowedExactly) {
  const std::string path = write("t.csv", "t,x,y,z,yaw\n0,-3,-2,1.5,0\n4,-3,0.5,1.5,0\n");
  ReplayOptions o = parseReplayArgs({"--world", kSmallWorld, "--path", path, "--out", (dir_ / "o").string()});
  const ReplayResult r = runReplay(o);
  EXPECT_TRUE(r.completed);
  EXPECT_NEAR(r.duration_s, 4.0, 1e-6);
  EXPECT_NEAR(r.distance_m, 2.5, 1e-6);
}

TEST(ReplayArgs, BadArgumentsAreUsageErrors) {
  EXPECT_THROW(parseReplayArgs({}), UsageError);
  EXPECT_THROW(parseReplayArgs({"--world", "w", "--path", "p"}), UsageError);
  EXPECT_THROW(parseReplayArgs({"--world", "w", "--path", "p", "--out", "o", "--camera-rate", "0"}), UsageError);
  EXPECT_THROW(parseReplayArgs({"--world", "w", "--path", "p", "--out", "o", "--camera-rate", "fast"}), UsageError);
  EXPECT_THROW(parseReplayArgs({"--world", "w", "--path", "p", "--out", "o", "--bogus", "1"}), UsageError);
  EXPECT_THROW(parseReplayArgs({"--world"}), UsageError);
  EXPECT_THROW(parseReplayArgs({"--world", "w", "--path", "p", "--out", "o", "--image-width", "1e12"}), UsageError);
  EXPECT_THROW(parseReplayArgs({"--world", "w", "--path", "p", "--out", "o", "--seed", "-3"}), UsageError);
  EXPECT_EQ(parseReplayArgs({"--world", "w", "--path", "p", "--out", "o", "--seed", "18446744073709551615"}).seed,
            18446744073709551615ull);
  bool help = false;
  parseReplayArgs({"--help"}, &help);
  EXPECT_TRUE(help);
}

TEST_F(ReplayTest, ExecutableExitCodes) {
  const std::string exe = SWAP_SIM_EXE;
  const std::string quiet = " >/dev/null 2>&1";
  auto code = [](int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; };
  const std::string path = write("p.csv", "-3,-2,1.5,0\n");
  EXPECT_EQ(code(std::system((exe + " --bogus" + quiet).c_str())), 2);
  EXPECT_EQ(code(std::system((exe + " --world /no/such.yaml --path " + path + " --out " + dir_.string() + quiet).c_str())), 2);
  const std::string bad_world = write("bad.yaml", "bounds: {min: [0,0,0], max: [1,1,1]}\nstart: {x: 0.5, y: 0.5, z: 0.5}\n"
                                                   "objects: [{name: tank_1, cylinder: {radius: -1, height: 1}}]\n");
  EXPECT_EQ(code(std::system((exe + " --world " + bad_world + " --path " + path + " --out " + dir_.string() + quiet).c_str())), 2);
  EXPECT_EQ(code(std::system((exe + " --world " + kSmallWorld + " --path " + path + " --out " + (dir_ / "ok").string() + quiet).c_str())), 0);
  EXPECT_TRUE(fs::exists(dir_ / "ok" / "summary.json"));
}

}  // namespace
}  // namespace swap::sim
