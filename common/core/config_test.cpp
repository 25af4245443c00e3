#include "core/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

using swap::core::Config;
using swap::core::ConfigError;
using testing::HasSubstr;

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Config, ReadsTypedValuesWithDottedKeys) {
  const auto cfg = Config::fromString("voxel: 0.2\ncamera:\n  hfov_deg: 120\n  name: cam\nflag: true\n", "t.yaml");
  EXPECT_DOUBLE_EQ(cfg.getDouble("voxel", {0.01, 5}), 0.2);
  EXPECT_EQ(cfg.getInt("camera.hfov_deg", {1, 360}), 120);
  EXPECT_EQ(cfg.getString("camera.name"), "cam");
  EXPECT_TRUE(cfg.getBool("flag"));
  EXPECT_NO_THROW(cfg.rejectUnknownKeys());
}

TEST(Config, MissingRequiredKeyNamesKeyAndFile) {
  const auto cfg = Config::fromString("a: 1\n", "svc.yaml");
  EXPECT_EQ(errorOf([&] { cfg.getDouble("voxel"); }), "svc.yaml: key 'voxel': missing (required)");
}

TEST(Config, FallbackUsedOnlyWhenAbsent) {
  const auto cfg = Config::fromString("rate: 5\n", "svc.yaml");
  EXPECT_DOUBLE_EQ(cfg.getDouble("rate", 1.0), 5.0);
  EXPECT_DOUBLE_EQ(cfg.getDouble("other", 1.5), 1.5);
}

TEST(Config, OutOfRangeAndWrongTypeAreRejected) {
  const auto cfg = Config::fromString("voxel: 7\nname: [1, 2]\ncount: abc\nnan: .nan\n", "svc.yaml");
  EXPECT_THAT(errorOf([&] { cfg.getDouble("voxel", {0.01, 5}); }), HasSubstr("key 'voxel': must be in [0.01, 5]"));
  EXPECT_THAT(errorOf([&] { cfg.getString("name"); }), HasSubstr("key 'name': must be a string"));
  EXPECT_THAT(errorOf([&] { cfg.getInt("count"); }), HasSubstr("key 'count': must be a whole number"));
  EXPECT_THAT(errorOf([&] { cfg.getDouble("nan"); }), HasSubstr("key 'nan': must be finite"));
}

TEST(Config, UnknownKeyIsRejected) {
  const auto cfg = Config::fromString("voxel: 0.2\nvoxle_size: 0.3\n", "svc.yaml");
  cfg.getDouble("voxel");
  EXPECT_THAT(errorOf([&] { cfg.rejectUnknownKeys(); }), HasSubstr("key 'voxle_size': unknown key"));
}

TEST(Config, MalformedYamlNamesLine) {
  EXPECT_THAT(errorOf([] { Config::fromString("a: 1\nb: [1, 2\n", "bad.yaml"); }),
              HasSubstr("bad.yaml: malformed YAML at line"));
  EXPECT_THAT(errorOf([] { Config::fromString("- 1\n- 2\n", "list.yaml"); }), HasSubstr("top level must be a mapping"));
}

TEST(Config, ChoicesAndLists) {
  const auto cfg = Config::fromString("mode: SWAP\nbounds: [0, 1, 2]\nshort: [1]\n", "svc.yaml");
  EXPECT_EQ(cfg.getChoice("mode", {"swap", "gbplanner"}), "swap");
  EXPECT_EQ(cfg.getDoubles("bounds", 3), (std::vector<double>{0, 1, 2}));
  EXPECT_THAT(errorOf([&] { cfg.getDoubles("short", 3); }), HasSubstr("key 'short': must be a list of 3 numbers"));
  const auto bad = Config::fromString("mode: lkh\n", "svc.yaml");
  EXPECT_THAT(errorOf([&] { bad.getChoice("mode", {"swap", "gbplanner"}); }), HasSubstr("must be one of swap, gbplanner"));
}

TEST(Config, MissingFileIsAConfigError) {
  EXPECT_THAT(errorOf([] { Config::fromFile("/nonexistent/x.yaml"); }), HasSubstr("cannot open config file"));
}

TEST(Config, ResolveHonoursExplicitThenEnvironment) {
  EXPECT_EQ(swap::core::resolveConfigPath("swap_mapping", std::filesystem::path("/tmp/a.yaml")), "/tmp/a.yaml");
  setenv("SWAP_MAPPING_CONFIG", "/tmp/env.yaml", 1);
  EXPECT_EQ(swap::core::resolveConfigPath("swap_mapping", std::nullopt), "/tmp/env.yaml");
  unsetenv("SWAP_MAPPING_CONFIG");
  EXPECT_EQ(swap::core::resolveConfigPath("swap_mapping", std::nullopt).filename(), "mapping.yaml");
}
