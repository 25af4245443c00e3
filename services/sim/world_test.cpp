#include "sim/world.hpp"

#include "sim/collision.hpp"
#include "sim/ray_caster.hpp"
#include "sim/world_check.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>

namespace swap::sim {
namespace {

namespace fs = std::filesystem;

const std::string kHeader = R"(
bounds: {min: [-10, -10, 0], max: [10, 10, 10]}
start: {x: 0, y: 0, z: 1, yaw_deg: 90}
objects:
)";

// Expects parseWorld to refuse `objects` with a message containing every fragment.
void expectRefused(const std::string& objects, const std::vector<std::string>& fragments,
                   const std::string& base_dir = ".") {
  try {
    parseWorld(kHeader + objects, "bad_world.yaml", base_dir);
    FAIL() << "accepted:\n" << objects;
  } catch (const WorldError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad_world.yaml: ", 0), 0u) << msg;
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

TEST(WorldParse, PrimitivesTessellateWithOutwardNormals) {
  const World w = test::worldFromYaml(kHeader + R"(
  - {name: b, semantic: 1, class: crate, transform: {translation: [1, 2, 3], yaw_deg: 30}, box: {size: [1, 2, 3]}}
  - {name: c, semantic: 2, cylinder: {radius: 1, height: 2, axis: x}}
  - {name: s, sphere: {radius: 0.5}}
  - {name: p, pipe: {radius: 0.2, points: [[0, 0, 0], [2, 0, 0], [2, 2, 0], [2, 2, 2]]}}
  - {name: t, torus: {major_radius: 1, minor_radius: 0.1}}
  - {name: e, elbow: {major_radius: 1, minor_radius: 0.1}, transform: {rpy_deg: [90, 0, 45]}}
  - {name: open, cylinder: {radius: 1, height: 1, caps: false}}
)");
  EXPECT_DOUBLE_EQ(w.start.yaw, M_PI / 2);
  ASSERT_EQ(w.objects.size(), 7u);
  // Every closed object: positive enclosed volume close to the analytic one.
  auto volume = [&](size_t i) {
    const auto& o = w.objects[i];
    double v = 0.0;
    for (uint32_t t = o.first_triangle; t < o.first_triangle + o.triangle_count; ++t)
      v += w.soup.corner(t, 0).dot(w.soup.corner(t, 1).cross(w.soup.corner(t, 2))) / 6.0;
    return v;
  };
  EXPECT_NEAR(volume(0), 6.0, 1e-9);
  EXPECT_NEAR(w.objects[0].area_m2, 22.0, 1e-9);
  EXPECT_NEAR(volume(1), 2.0 * M_PI, 0.05 * 2 * M_PI);
  EXPECT_NEAR(volume(2), 4.0 / 3.0 * M_PI * 0.125, 0.05 * 0.52);
  EXPECT_NEAR(volume(3), M_PI * 0.04 * 6.0, 0.05 * 0.75);  // mitred joints keep the length
  EXPECT_NEAR(volume(4), 2 * M_PI * M_PI * 1 * 0.01, 0.05 * 0.2);
  EXPECT_NEAR(volume(5), 0.25 * 2 * M_PI * M_PI * 0.01, 0.05 * 0.05);
  EXPECT_NEAR(w.objects[6].area_m2, 2 * M_PI, 0.02 * 2 * M_PI);  // open tube: side only
  // The box was rotated by 30 deg about z and moved.
  EXPECT_TRUE(w.objects[0].aabb.center().isApprox(Eigen::Vector3d(1, 2, 3), 1e-9));
  const auto sem = w.semantics();
  ASSERT_EQ(sem.size(), 2u);
  EXPECT_EQ(sem[0].id, 1);
  EXPECT_EQ(sem[0].semantic_class, "crate");
  EXPECT_EQ(sem[1].object_name, "c");
  for (size_t t = 0; t < w.soup.size(); ++t) EXPECT_EQ(w.soup.triangle_semantic[t], w.objects[w.soup.triangle_object[t]].semantic_id);
}

TEST(WorldParse, MeshObjectsLoadRelativeToTheWorldFile) {
  const fs::path dir = fs::temp_directory_path() / ("swap_world_test_" + std::to_string(::getpid()));
  fs::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "tet.off") << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::ofstream(dir / "w.yaml") << kHeader << "  - {name: tet, semantic: 4, mesh: {file: meshes/tet.off, scale: 2}}\n";
  const World w = loadWorld((dir / "w.yaml").string());
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].triangle_count, 4u);
  EXPECT_NEAR(w.objects[0].aabb.max().x(), 2.0, 1e-12);
  fs::remove_all(dir);
}

TEST(WorldParse, ErrorsNameFileObjectAndKey) {
  expectRefused("  - {name: tank_1, cylinder: {radius: -3, height: 8}}\n", {"object 'tank_1'", "key 'radius'", "> 0"});
  expectRefused("  - {name: crate, box: {size: [1, -2, 1]}}\n", {"object 'crate'", "key 'size'", "> 0"});
  expectRefused("  - {name: crate, box: {size: [1, 2, 1], colour: red}}\n", {"object 'crate'", "key 'colour'", "unknown"});
  expectRefused("  - {name: crate, sematic: 3, box: {size: [1, 1, 1]}}\n", {"object 'crate'", "key 'sematic'", "unknown"});
  expectRefused("  - {name: a, semantic: 5, box: {size: [1, 1, 1]}}\n  - {name: b, semantic: 5, sphere: {radius: 1}}\n",
                {"object 'b'", "key 'semantic'", "already used by object 'a'"});
  expectRefused("  - {name: m, mesh: {file: no/such/file.obj}}\n", {"object 'm'", "key 'file'", "missing mesh file"});
  expectRefused("  - {name: z, semantic: 0, sphere: {radius: 1}}\n", {"object 'z'", "key 'semantic'", "integer > 0"});
  expectRefused("  - {name: f, semantic: 1.5, sphere: {radius: 1}}\n", {"key 'semantic'"});
  expectRefused("  - {name: n, sphere: {radius: .nan}}\n", {"object 'n'", "key 'radius'", "finite"});
  expectRefused("  - {name: h, sphere: {radius: 1e300}}\n", {"object 'h'", "key 'radius'", "100000"});
  expectRefused("  - {name: h, transform: {translation: [0, 1e9, 0]}, sphere: {radius: 1}}\n", {"key 'translation'"});
  expectRefused("  - {name: two, sphere: {radius: 1}, box: {size: [1, 1, 1]}}\n", {"object 'two'", "second shape"});
  expectRefused("  - {name: none}\n", {"object 'none'", "needs one shape"});
  expectRefused("  - {name: d, sphere: {radius: 1}}\n  - {name: d, sphere: {radius: 1}}\n", {"object 'd'", "key 'name'"});
  expectRefused("  - {name: p, pipe: {radius: 0.1, points: [[0, 0, 0], [0, 0, 0]]}}\n", {"object 'p'", "key 'points'", "coincide"});
  expectRefused("  - {name: p, pipe: {radius: 0.1, points: [[0, 0, 0], [1, 0, 0], [0, 0.1, 0]]}}\n", {"key 'points'", "120 deg"});
  expectRefused("  - {name: t, torus: {major_radius: 1, minor_radius: 2}}\n", {"object 't'", "key 'minor_radius'"});
  expectRefused("  - {name: c, cylinder: {radius: 1, height: 1, caps: maybe}}\n", {"key 'caps'"});
  expectRefused("  - {name: c, cylinder: {radius: 1, height: 1, axis: w}}\n", {"key 'axis'"});
  expectRefused("  - {name: r, transform: {rpy_deg: [0, 0, 1], yaw_deg: 3}, sphere: {radius: 1}}\n", {"key 'yaw_deg'"});
  expectRefused("  - {name: r, transform: {translation: [0, 0]}, sphere: {radius: 1}}\n", {"key 'translation'", "3 numbers"});
}

TEST(WorldParse, TopLevelErrors) {
  auto refuse = [](const std::string& yaml, const std::string& fragment) {
    try {
      parseWorld(yaml, "top.yaml", ".");
      FAIL() << yaml;
    } catch (const WorldError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::string obj = "objects: [{name: a, sphere: {radius: 1}}]\n";
  refuse("bounds: {min: [0, 0, 0], max: [1, 1, 1]}\n" + obj, "key 'start' is missing");
  refuse("bounds: {min: [0, 0, 0], max: [1, 1, 1]}\nstart: {x: 5, y: 0, z: 0}\n" + obj, "inside 'bounds'");
  refuse("bounds: {min: [0, 0, 0], max: [0, 1, 1]}\nstart: {x: 0, y: 0, z: 0}\n" + obj, "key 'max'");
  refuse("bounds: {min: [0, 0, 0], max: [1, 1, 1]}\nstart: {x: 0, y: 0, z: 0}\nobjects: []\n", "key 'objects'");
  refuse("bounds: {min: [0, 0, 0], max: [1, 1, 1]}\nstart: {x: 0, y: 0, z: 0}\ngravity: 9.8\n" + obj, "key 'gravity'");
  refuse("bounds: [\n", "not valid YAML");
  EXPECT_THROW(loadWorld("/nonexistent/world.yaml"), WorldError);
}

// The shipped worlds parse, have the promised semantics, and start in free space.
// `kinds`: distinct semantic classes (0: every semantic its own).
void checkShippedWorld(const std::string& file, size_t semantics, const Eigen::Vector3d& size, size_t kinds = 0) {
  const World w = loadWorld(std::string(SWAP_SOURCE_DIR) + "/config/worlds/" + file);
  EXPECT_EQ(w.semantics().size(), semantics) << file;
  EXPECT_TRUE(w.bounds.sizes().isApprox(size, 1e-9)) << file;
  std::set<std::string> classes;
  for (const auto& s : w.semantics()) {
    EXPECT_GT(s.area_m2, 1.0) << s.object_name;
    EXPECT_FALSE(s.semantic_class.empty()) << s.object_name;
    classes.insert(s.semantic_class);
  }
  EXPECT_EQ(classes.size(), kinds ? kinds : semantics) << file;  // different kinds of things
  const RayCaster caster(w.soup);
  const CollisionChecker checker(caster, {0.38, 0.38, 0.24});
  EXPECT_FALSE(checker.collides(w.start)) << file;
  // Clearance around the start: a box 1 m wider still fits.
  EXPECT_FALSE(CollisionChecker(caster, {1.4, 1.4, 1.2}).collides(w.start)) << file;
}

TEST(ShippedWorlds, ChemicalPlant) { checkShippedWorld("chemical_plant.yaml", 6, {44, 28, 20}); }

TEST(ShippedWorlds, ChemicalPlantSemanticsCanBeInspected) {
  // Upper bound of the coverage metric with free, level viewpoints 0.6 m out and 0.1 m clearance:
  // most of every semantic must be reachable, but not all (occlusion and tight gaps are intended).
  const Simulator sim(loadWorld(std::string(SWAP_SOURCE_DIR) + "/config/worlds/chemical_plant.yaml"), {});
  const WorldReport r = checkWorld(sim);
  EXPECT_FALSE(r.start_in_collision);
  EXPECT_GT(r.reachable_fraction, 0.9);
  EXPECT_LT(r.reachable_fraction, 1.0);
  for (const auto& s : r.semantics) EXPECT_GT(s.reachable_fraction, 0.5) << s.info.object_name;
  EXPECT_NE(worldReportJson(r).find("\"pipe_rack_section\""), std::string::npos);
}

TEST(ShippedWorlds, AGimbalReachesTheFlatTopsALevelCameraCannot) {
  const World world = loadWorld(std::string(SWAP_SOURCE_DIR) + "/config/worlds/small_test.yaml");
  SimulatorParams level, gimbal;
  gimbal.vehicle.gimbal_min_pitch_deg = -90;
  gimbal.vehicle.gimbal_max_pitch_deg = 30;
  const double fixed = checkWorld(Simulator(world, level)).reachable_fraction;
  const double tilted = checkWorld(Simulator(world, gimbal)).reachable_fraction;
  // The cabinet's and the tank's tops (4.1 of 50.3 m^2) need a downward look.
  EXPECT_GT(tilted, fixed + 0.06);
}
TEST(ShippedWorlds, SmallTest) { checkShippedWorld("small_test.yaml", 2, {12, 10, 6}); }
TEST(ShippedWorlds, Basement) { checkShippedWorld("basement.yaml", 4, {30, 20, 4.5}); }
TEST(ShippedWorlds, Yard) { checkShippedWorld("yard.yaml", 5, {40, 30, 15}); }
TEST(ShippedWorlds, ScannedParts) { checkShippedWorld("scanned_parts.yaml", 4, {30, 24, 10}); }
// The scaling study's site: ten times the default world's volume, sixteen semantics of eleven kinds.
TEST(ShippedWorlds, LargeSite) { checkShippedWorld("large_site.yaml", 16, {100, 100, 25}, 11); }

// The worlds of other kinds keep what their documentation promises with the shipped gimbal camera:
// most of their surface, and much of every semantic, can be seen at all (WORLD_FORMAT.md).
TEST(ShippedWorlds, TheOtherWorldsCanMostlyBeInspected) {
  SimulatorParams gimbal;
  gimbal.vehicle.gimbal_min_pitch_deg = -90;
  gimbal.vehicle.gimbal_max_pitch_deg = 30;
  for (const std::string file : {"basement.yaml", "yard.yaml", "scanned_parts.yaml", "large_site.yaml"}) {
    const WorldReport r = checkWorld(Simulator(loadWorld(std::string(SWAP_SOURCE_DIR) + "/config/worlds/" + file), gimbal));
    EXPECT_FALSE(r.start_in_collision) << file;
    EXPECT_GT(r.reachable_fraction, 0.85) << file;
    EXPECT_LT(r.reachable_fraction, 1.0) << file;
    for (const auto& s : r.semantics) EXPECT_GT(s.reachable_fraction, 0.6) << file << ": " << s.info.object_name;
  }
}

}  // namespace
}  // namespace swap::sim
