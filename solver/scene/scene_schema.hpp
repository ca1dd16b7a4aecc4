#pragma once
// The scene-file schema: every section and key millsim accepts, with its type,
// SI unit, default and allowed range. Validation, default filling, the
// resolved scene.toml and docs/scene-reference.md all come from this table.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

namespace millsim::scene {

using Vector3 = std::array<double, 3>;
using NamePair = std::array<std::string, 2>;
using SceneValue = std::variant<double, std::int64_t, bool, std::string, Vector3, NamePair>;

enum class ValueKind { Real, Integer, Boolean, String, Vector3, Choice, NamePair };

struct Bounds {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_inclusive = true;
  bool upper_inclusive = true;

  bool contains(double x) const;
  std::string describe(bool integral = false) const;  // "[0, 0.5)", "> 0", "any"
};

struct KeySpec {
  std::string path;  // dotted; "*" stands for a user-chosen table name
  ValueKind kind;
  std::string unit;  // SI unit, "-" when dimensionless
  bool required;
  bool has_default;          // false: optional, absent unless the scene gives it
  SceneValue default_value;  // used when !required && has_default
  Bounds bounds;             // Real and Integer only
  std::vector<std::string> choices;  // Choice only
  std::string description;

  std::string expected() const;  // "a number in [0, 0.5)", for error messages
};

// Required: the scene must have it (when its parent is there).
// Always: filled with defaults when absent (when its parent is there).
// Optional: only present when the scene writes it; a scene pays nothing for it.
enum class Presence { Required, Always, Optional };

struct SectionSpec {
  std::string path;  // dotted; "*" for user-named tables
  Presence presence;
  bool named_children;  // children are tables named by the user ([materials.bead])
  std::string description;
};

const std::vector<SectionSpec>& scene_sections();
const std::vector<KeySpec>& scene_keys();

const KeySpec* find_key(const std::string& schema_path);
const SectionSpec* find_section(const std::string& schema_path);

// "materials.bead.density" → "materials.*.density" (named segments to "*").
std::string schema_path_of(const std::string& concrete_path);

// Shortest text that reads back as the same TOML value ("1e-05", "0.5",
// "[0.0, 0.0, -9.81]", "\"bead\"").
std::string format_value(const SceneValue& value);

}  // namespace millsim::scene
