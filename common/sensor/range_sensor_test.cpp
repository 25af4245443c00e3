#include "sensor/range_sensor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/temp_dir.hpp"

using swap::core::Config;
using swap::core::ConfigError;
using swap::sensor::loadRangeSensor;
using swap::sensor::Pattern;
using swap::sensor::RangeSensor;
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

TEST(RangeSensor, ShippedSensorIsThePapersLidar) {
  const RangeSensor s = loadRangeSensor("");
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(s.pattern, Pattern::kSpinning);
  EXPECT_EQ(s.channels, 64);
  EXPECT_EQ(s.columns, 1024);
  EXPECT_DOUBLE_EQ(s.verticalFovDeg(), 90);
  EXPECT_DOUBLE_EQ(s.max_range_m, 50);
  EXPECT_FALSE(s.noise.any());  // the paper's reproduction is noise-free
  EXPECT_EQ(s.raysPerFrame(), 65536u);
}

TEST(RangeSensor, EveryPresetLoadsWithItsPublishedGeometry) {
  const auto names = swap::sensor::presetNames();
  EXPECT_THAT(names, testing::IsSupersetOf({"os0-128", "os1-64", "vlp-16", "mid-360", "d455"}));
  for (const auto& n : names) {
    const RangeSensor s = loadRangeSensor(n);
    EXPECT_EQ(s.name, n);
    EXPECT_TRUE(s.noise.any()) << n << ": a preset carries its sensor's noise";
  }
  const auto os0 = loadRangeSensor("os0-128");
  EXPECT_EQ(os0.channels, 128);
  EXPECT_DOUBLE_EQ(os0.verticalFovDeg(), 90);
  EXPECT_EQ(os0.raysPerFrame(), 131072u);
  EXPECT_DOUBLE_EQ(loadRangeSensor("os1-64").verticalFovDeg(), 45);
  const auto vlp = loadRangeSensor("vlp-16");
  EXPECT_EQ(vlp.channels, 16);
  EXPECT_DOUBLE_EQ(vlp.verticalFovDeg(), 30);
  const auto mid = loadRangeSensor("mid-360");
  EXPECT_EQ(mid.pattern, Pattern::kRosette);
  EXPECT_DOUBLE_EQ(mid.min_elevation_deg, -7);
  EXPECT_DOUBLE_EQ(mid.max_elevation_deg, 52);
  EXPECT_DOUBLE_EQ(mid.centreElevationDeg(), 22.5);
  const auto d455 = loadRangeSensor("d455");
  EXPECT_EQ(d455.pattern, Pattern::kPinhole);
  EXPECT_EQ(d455.columns, 848);
  EXPECT_EQ(d455.channels, 480);
  EXPECT_DOUBLE_EQ(d455.rate_hz, 30);
  EXPECT_DOUBLE_EQ(d455.min_range_m, 0.4);
  EXPECT_DOUBLE_EQ(d455.max_range_m, 6);
  EXPECT_EQ(d455.raysPerFrame(), 212u * 120u);
  EXPECT_NEAR(d455.noise.sigma(4.0), 0.08, 1e-9);  // 2 % at 4 m
}

TEST(RangeSensor, ServiceConfigPicksPresetOrFileAndNamesTheKey) {
  EXPECT_EQ(loadRangeSensor(Config::fromString("sensor: vlp-16\n", "svc.yaml")).name, "vlp-16");
  EXPECT_EQ(loadRangeSensor(Config::fromString("other: 1\n", "svc.yaml")).name, "paper");
  EXPECT_THAT(errorOf([] { loadRangeSensor(Config::fromString("sensor: vlp-61\n", "svc.yaml")); }),
              testing::AllOf(HasSubstr("svc.yaml: key 'sensor'"), HasSubstr("vlp-16"), HasSubstr("neither a preset")));
  swap::core::TempDir dir("sensor");
  const auto file = dir.file("mine.yaml");
  std::ofstream(file) << "name: mine\npattern: spinning\nhorizontal_fov_deg: 360\nelevation_deg: [-10, 30]\n"
                         "channels: 32\ncolumns: 512\nrange_m: [0.2, 30]\nrate_hz: 20\n";
  const auto mine = loadRangeSensor(file);
  EXPECT_EQ(mine.name, "mine");
  EXPECT_DOUBLE_EQ(mine.centreElevationDeg(), 10);
  EXPECT_FALSE(mine.noise.any());
}

TEST(RangeSensor, BadSensorFileNamesFileAndKey) {
  swap::core::TempDir dir("sensor");
  const auto file = dir.file("bad.yaml");
  const std::string base =
      "name: bad\npattern: spinning\nhorizontal_fov_deg: 360\nchannels: 32\ncolumns: 512\nrate_hz: 10\n";
  std::ofstream(file) << base << "elevation_deg: [30, -10]\nrange_m: [0.2, 30]\n";
  EXPECT_THAT(errorOf([&] { loadRangeSensor(file); }), HasSubstr("bad.yaml: key 'elevation_deg'"));
  std::ofstream(file) << base << "elevation_deg: [-10, 30]\nrange_m: [0.2, 30]\nnoise:\n  dropuot: 0.1\n";
  EXPECT_THAT(errorOf([&] { loadRangeSensor(file); }), HasSubstr("key 'noise.dropuot': unknown key"));
  std::ofstream(file) << "name: cam\npattern: pinhole\nhorizontal_fov_deg: 87\nelevation_deg: [-20, 29]\n"
                         "channels: 480\ncolumns: 848\nrange_m: [0.4, 6]\nrate_hz: 30\n";
  EXPECT_THAT(errorOf([&] { loadRangeSensor(file); }), HasSubstr("symmetric"));
}
