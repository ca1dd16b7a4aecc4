#pragma once
// A validated scene: the resolved key/value table (every default filled in,
// every value checked) and the typed view of it that the solver uses.

#include "scene_schema.hpp"

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace millsim::scene {

struct ResolvedEntry {
  SceneValue value;
  std::string file;  // where the value came from: the scene file, "--set", or "default"
  int line = 0;      // 1-based line in that file, 0 when unknown
};

struct ResolvedScene {
  std::string file;                               // the scene file as given on the command line
  std::map<std::string, ResolvedEntry> values;    // concrete dotted path → value
  std::set<std::string> sections;                 // concrete paths of the sections present

  bool has(const std::string& path) const { return values.count(path) != 0; }
  double real(const std::string& path) const;
  std::int64_t integer(const std::string& path) const;
  const std::string& text(const std::string& path) const;
  Vector3 vector3(const std::string& path) const;
  // Names of the user-named tables under a section with named children.
  std::vector<std::string> table_names(const std::string& section) const;
};

struct Box {
  Vector3 lower;  // m
  Vector3 upper;  // m
};

struct Material {
  std::string name;
  double density;           // kg/m³
  double youngs_modulus;    // Pa
  double poisson_ratio;     // -
  double sliding_friction;  // -
  double rolling_friction;  // -
  double damping_ratio;     // fraction of critical damping
};

struct ParticleBlock {
  int material;                // index into Scene::materials
  std::int64_t count;
  double radius;               // m
  Vector3 initial_velocity;    // m/s
  Box region;
};

struct Scene {
  ResolvedScene resolved;
  double end_time;             // s
  double time_step;            // s
  Vector3 gravity;             // m/s²
  std::int64_t seed;
  std::int64_t check_interval;  // steps
  double output_interval;      // s
  double progress_interval;    // s (wall clock)
  std::optional<Box> domain;
  std::vector<Material> materials;
  std::optional<ParticleBlock> particles;

  long long step_count() const;          // steps to reach end_time
  long long steps_per_output() const;    // output every this many steps
};

// Number of spheres of the given radius that the lattice fits in a box.
long long lattice_capacity(const Box& region, double radius);

// Parse, apply the --set overrides ("key.path=value"), validate and type the
// scene. Throws InputError listing every problem found, one line each.
Scene load_scene(const std::string& file, const std::vector<std::string>& overrides = {});

// The resolved scene as TOML (schema order, units in comments); reads back
// into the same scene.
std::string resolved_scene_toml(const ResolvedScene& scene, const std::string& version);

// docs/scene-reference.md, generated from the schema.
std::string scene_reference_markdown();

}  // namespace millsim::scene
