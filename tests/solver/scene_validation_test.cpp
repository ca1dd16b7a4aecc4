// Scene validation: every kind of bad input gives exactly one issue naming the
// file, the line, the key path, the value and what is expected; good scenes
// resolve with every default filled in and read back unchanged.

#include "bad_scene_cases.hpp"
#include "solver/dem/insertion.hpp"
#include "solver/dem/mesh_parts.hpp"
#include "solver/errors.hpp"
#include "solver/scene/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>

namespace millsim::scene {
namespace {

namespace fs = std::filesystem;

fs::path write_scene(const std::string& name, const std::string& text)
{
  const fs::path dir = fs::temp_directory_path() / "millsim_scene_tests";
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".toml");
  std::ofstream(file) << text;
  return file;
}

// What `millsim check` does: validate the scene, build its mesh parts, then
// plan the insertion (which can still find that the particles do not fit).
Scene validate(const std::string& file, const std::vector<std::string>& overrides = {})
{
  Scene scene = load_scene(file, overrides);
  const dem::MeshParts meshes = dem::build_mesh_parts(scene);
  if (scene.particles) {
    const dem::MeshClearance clearance(meshes.parts);
    dem::insert_particles(scene, meshes.parts.empty() ? nullptr : &clearance);
  }
  return scene;
}

class BadScene : public ::testing::TestWithParam<testing::BadSceneCase> {};

TEST_P(BadScene, GivesOneIssueNamingTheKey)
{
  const auto& c = GetParam();
  const fs::path file = write_scene(c.name, c.scene);
  try {
    validate(file.string(), c.overrides);
    FAIL() << "the scene was accepted";
  } catch (const InputError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    const InputIssue& issue = e.issues().front();
    EXPECT_EQ(issue.file, c.from_set ? "--set" : file.string());
    EXPECT_EQ(issue.key, c.key);
    if (c.line >= 0) {
      EXPECT_EQ(issue.line, c.line) << issue.message();
    }
    EXPECT_NE(issue.message().find(c.fragment), std::string::npos) << issue.message();
    EXPECT_EQ(issue.message().find('\n'), std::string::npos) << "message spans several lines";
  }
}

INSTANTIATE_TEST_SUITE_P(EveryKind, BadScene, ::testing::ValuesIn(testing::bad_scene_cases()),
                         [](const auto& info) { return info.param.name; });

TEST(SceneValidation, ReportsEveryProblemInFileOrder)
{
  std::string text = testing::edit("density = 3900.0", "density = -1.0");
  text.replace(text.find("time_step = 1e-6"), 16, "time_step = -1.0");
  const fs::path both = write_scene("two_problems", text);
  try {
    validate(both.string());
    FAIL() << "the scene was accepted";
  } catch (const InputError& e) {
    ASSERT_EQ(e.issues().size(), 2u) << e.what();
    EXPECT_EQ(e.issues()[0].key, "simulation.time_step");
    EXPECT_EQ(e.issues()[1].key, "materials.bead.density");
  }
}

TEST(SceneValidation, UnreadableFileIsInputError)
{
  try {
    load_scene("/nonexistent/scene.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml: expected a readable TOML scene file"), std::string::npos) << e.what();
  }
}

TEST(SceneValidation, DefaultsAreFilledIn)
{
  const Scene scene = load_scene(write_scene("defaults", testing::valid_scene).string());
  EXPECT_EQ(scene.gravity, (Vector3{0, 0, -9.81}));
  EXPECT_EQ(scene.output_interval, 0.01);
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_EQ(scene.materials[0].poisson_ratio, 0.21);
  EXPECT_EQ(scene.materials[0].damping_ratio, 0.5);
  EXPECT_EQ(scene.resolved.values.at("output.interval").file, "default");
  EXPECT_EQ(scene.resolved.table_names("plane_walls").size(), 0u) << "an optional section absent from the scene stays absent";
  EXPECT_FALSE(scene.resolved.sections.count("plane_walls"));
  EXPECT_EQ(scene.step_count(), 100);  // 1e-4 s / 1e-6 s, exact in decimal despite binary round-off
  // Pair defaults are the means of the two materials' values (one material here).
  EXPECT_EQ(scene.pairs[0][0].sliding_friction, 0.11);
}

TEST(SceneValidation, FluidDefaultsToWaterWithTheStepFromTheCourantNumber)
{
  const Scene scene = load_scene(write_scene("fluid", testing::valid_fluid_scene).string());
  ASSERT_TRUE(scene.fluid);
  EXPECT_FALSE(scene.fluid->cross);
  EXPECT_EQ(scene.fluid->density, 1000.0);     // paper Table 1, water
  EXPECT_EQ(scene.fluid->viscosity, 1.052e-3);
  EXPECT_FALSE(scene.fluid->slip_walls);
  // courant·h/√(2·|g|·H): 0.2 · 0.0025 m / √(2 · 9.81 · 0.01) m/s; round-off only.
  EXPECT_NEAR(scene.time_step, 0.2 * 0.0025 / std::sqrt(2 * 9.81 * 0.01), 1e-15);
}

TEST(SceneValidation, MillFluidFillsTheChamberWithTheStepFromTheRimSpeed)
{
  const Scene scene = load_scene(write_scene("mill_fluid", testing::valid_mill_fluid_scene).string());
  ASSERT_TRUE(scene.fluid && scene.mill);
  EXPECT_TRUE(scene.fluid->fills_mill);
  EXPECT_EQ(scene.fluid->inflow_rate, 6.667e-5);
  // courant·h/U with U the rim speed 300 rpm × 2π/60 × 0.06 m (the inlet's
  // plug, 6.667e-5 m³/s over π·(0.01 m)², is slower); round-off only.
  EXPECT_NEAR(scene.time_step, 0.2 * 0.01 / (300 * 2 * M_PI / 60 * 0.06), 1e-15);
}

TEST(SceneValidation, SetOverridesTakeEffect)
{
  const Scene scene = load_scene(write_scene("overrides", testing::valid_scene).string(),
                                 {"simulation.time_step=2e-6", "particles.material=bead", "output.interval=0.005",
                                  "simulation.gravity=[0, 0, -1.62]"});
  EXPECT_EQ(scene.time_step, 2e-6);
  EXPECT_EQ(scene.output_interval, 0.005);
  EXPECT_EQ(scene.gravity, (Vector3{0, 0, -1.62}));
  EXPECT_EQ(scene.resolved.values.at("simulation.time_step").file, "--set");
}

TEST(SceneValidation, ResolvedSceneReadsBackIdentically)
{
  const fs::path demo = fs::path(MILLSIM_SOURCE_DIR) / "scenes" / "demo.toml";
  const Scene first = load_scene(demo.string(), {"simulation.time_step_factor=0.15"});
  const fs::path copy = write_scene("resolved", resolved_scene_toml(first.resolved, "test"));
  const Scene second = load_scene(copy.string());
  ASSERT_EQ(first.resolved.values.size(), second.resolved.values.size());
  for (const auto& [path, entry] : first.resolved.values) {
    ASSERT_TRUE(second.resolved.has(path)) << path;
    EXPECT_EQ(entry.value, second.resolved.values.at(path).value) << path;
    EXPECT_NE(second.resolved.values.at(path).file, "default") << path << " must be written out, not left to the default";
  }
  EXPECT_EQ(first.resolved.sections, second.resolved.sections);
}

}  // namespace
}  // namespace millsim::scene
