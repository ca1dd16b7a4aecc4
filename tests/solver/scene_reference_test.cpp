// docs/scene-reference.md is generated from the schema; this keeps the two
// equal, so the documentation cannot drift from what the code accepts.

#include "solver/scene/scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace millsim::scene {
namespace {

TEST(SceneReference, DocumentMatchesTheSchema)
{
  const std::filesystem::path doc = std::filesystem::path(MILLSIM_SOURCE_DIR) / "docs" / "scene-reference.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc << " is missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), scene_reference_markdown())
      << "docs/scene-reference.md is out of date: regenerate it with `millsim scene-reference > docs/scene-reference.md`";
}

TEST(SceneReference, EveryKeyHasAUnitAndADescription)
{
  for (const auto& key : scene_keys()) {
    EXPECT_FALSE(key.unit.empty()) << key.path;
    EXPECT_FALSE(key.description.empty()) << key.path;
    EXPECT_NE(find_section(key.path.substr(0, key.path.rfind('.'))), nullptr) << key.path << " has no section";
  }
}

}  // namespace
}  // namespace millsim::scene
