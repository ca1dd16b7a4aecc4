#include "scene_schema.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace millsim::scene {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Bounds positive() { return {0, inf, false, true}; }
Bounds non_negative() { return {0, inf, true, true}; }
Bounds closed(double lo, double hi) { return {lo, hi, true, true}; }

KeySpec real(std::string path, std::string unit, double fallback, Bounds bounds, std::string description)
{
  return {std::move(path), ValueKind::Real, std::move(unit), false, fallback, bounds, {}, std::move(description)};
}
KeySpec required_real(std::string path, std::string unit, Bounds bounds, std::string description)
{
  return {std::move(path), ValueKind::Real, std::move(unit), true, 0.0, bounds, {}, std::move(description)};
}
KeySpec integer(std::string path, std::string unit, std::int64_t fallback, Bounds bounds, std::string description)
{
  return {std::move(path), ValueKind::Integer, std::move(unit), false, fallback, bounds, {}, std::move(description)};
}
KeySpec required_integer(std::string path, std::string unit, Bounds bounds, std::string description)
{
  return {std::move(path), ValueKind::Integer, std::move(unit), true, std::int64_t{0}, bounds, {}, std::move(description)};
}
KeySpec vector3(std::string path, std::string unit, Vector3 fallback, std::string description)
{
  return {std::move(path), ValueKind::Vector3, std::move(unit), false, fallback, {}, {}, std::move(description)};
}
KeySpec required_vector3(std::string path, std::string unit, std::string description)
{
  return {std::move(path), ValueKind::Vector3, std::move(unit), true, Vector3{0, 0, 0}, {}, {}, std::move(description)};
}
KeySpec required_string(std::string path, std::string description)
{
  return {std::move(path), ValueKind::String, "-", true, std::string(), {}, {}, std::move(description)};
}

}  // namespace

const std::vector<SectionSpec>& scene_sections()
{
  static const std::vector<SectionSpec> sections = {
      {"simulation", Presence::Required, false, "Time integration: how long, how fine, and body forces."},
      {"output", Presence::Always, false, "What the run writes into its directory, and how often."},
      {"domain", Presence::Optional, false,
       "An axis-aligned box that bounds the scene. Written to the results as the triangle mesh `domain` "
       "(12 triangles, normals inwards) so ParaView shows the extent of the scene."},
      {"materials", Presence::Optional, true,
       "Named materials, one table each: `[materials.NAME]`. Particles refer to a material by NAME."},
      {"materials.*", Presence::Optional, false, "One material."},
      {"particles", Presence::Optional, false,
       "A block of identical spheres placed on a simple cubic lattice (spacing one diameter, no overlap) "
       "filling `region` from its lower corner, x fastest, then y, then z."},
      {"particles.region", Presence::Required, false, "The box the lattice fills."},
  };
  return sections;
}

const std::vector<KeySpec>& scene_keys()
{
  static const std::vector<KeySpec> keys = {
      required_real("simulation.end_time", "s", positive(), "Simulated time at which the run stops."),
      required_real("simulation.time_step", "s", positive(),
                    "Time step of the explicit integrator (velocity Verlet). The run takes "
                    "ceil(end_time / time_step) steps."),
      vector3("simulation.gravity", "m/s²", {0, 0, -9.81}, "Gravitational acceleration."),
      integer("simulation.seed", "-", 1, closed(0, 2147483647),
              "Seed of every random choice, so a run at a fixed thread count is reproducible."),
      integer("simulation.check_interval", "steps", 100, closed(1, 1e9),
              "Steps between scans of the state for numerical failure (NaN or infinite values); a failure "
              "stops the run with exit 3. The state is also scanned before every output."),
      real("output.interval", "s", 0.01, positive(),
           "Simulated time between outputs (a frame in results.h5/xdmf and a row in timeseries.csv). The "
           "first output is at t = 0, the last at the end of the run. Must be at least simulation.time_step."),
      real("output.progress_interval", "s", 5.0, positive(),
           "Wall-clock seconds between progress lines when stderr is not a terminal (a terminal gets a "
           "line redrawn several times a second)."),
      required_vector3("domain.lower", "m", "Lower corner of the box."),
      required_vector3("domain.upper", "m", "Upper corner of the box; every component above the lower corner's."),
      required_real("materials.*.density", "kg/m³", positive(), "Solid density (paper Table 3: 3900 for the beads)."),
      real("materials.*.youngs_modulus", "Pa", 3e8, positive(),
           "Young's modulus for the contact stiffness (paper: 300 MPa, reduced 1000× from the real "
           "ceramic). Validated now; used once the contact model lands."),
      real("materials.*.poisson_ratio", "-", 0.21, {0, 0.5, true, false},
           "Poisson's ratio (paper Table 3: 0.21). Validated now; used once the contact model lands."),
      real("materials.*.sliding_friction", "-", 0.11, non_negative(),
           "Coulomb sliding friction coefficient (paper: 0.11 bead–bead). Validated now; used once the "
           "contact model lands."),
      real("materials.*.rolling_friction", "-", 0.01, non_negative(),
           "Rolling friction coefficient (paper: 0.01). Validated now; used once the contact model lands."),
      real("materials.*.damping_ratio", "-", 0.5, closed(0, 1),
           "Normal damping as a fraction of critical damping (paper: 0.5). Validated now; used once the "
           "contact model lands."),
      required_string("particles.material", "Name of a table in [materials]."),
      required_integer("particles.count", "-", closed(1, 1e8), "Number of spheres."),
      required_real("particles.radius", "m", positive(), "Sphere radius."),
      vector3("particles.initial_velocity", "m/s", {0, 0, 0}, "Velocity every sphere starts with."),
      required_vector3("particles.region.lower", "m", "Lower corner of the lattice box."),
      required_vector3("particles.region.upper", "m", "Upper corner of the lattice box."),
  };
  return keys;
}

const KeySpec* find_key(const std::string& schema_path)
{
  for (const auto& key : scene_keys())
    if (key.path == schema_path) return &key;
  return nullptr;
}

const SectionSpec* find_section(const std::string& schema_path)
{
  for (const auto& section : scene_sections())
    if (section.path == schema_path) return &section;
  return nullptr;
}

std::string schema_path_of(const std::string& concrete_path)
{
  std::string schema;
  std::istringstream segments(concrete_path);
  std::string segment;
  bool next_is_name = false;
  while (std::getline(segments, segment, '.')) {
    if (!schema.empty()) schema += '.';
    schema += next_is_name ? std::string("*") : segment;
    const SectionSpec* section = find_section(schema);
    next_is_name = section != nullptr && section->named_children;
  }
  return schema;
}

bool Bounds::contains(double x) const
{
  const bool above = lower_inclusive ? x >= lower : x > lower;
  const bool below = upper_inclusive ? x <= upper : x < upper;
  return above && below;
}

namespace {
std::string shortest(double x)
{
  char buffer[32];
  // Shortest digits that read back exactly, fixed or scientific as %g would
  // choose: 0.0002, 1e-05, 3e+08.
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::general);
  return std::string(buffer, result.ptr);
}
}  // namespace

std::string Bounds::describe(bool integral) const
{
  const auto number = [integral](double x) { return integral ? std::to_string(static_cast<long long>(x)) : shortest(x); };
  const bool no_lower = std::isinf(lower), no_upper = std::isinf(upper);
  if (no_lower && no_upper) return "any";
  if (no_upper) return (lower_inclusive ? ">= " : "> ") + number(lower);
  if (no_lower) return (upper_inclusive ? "<= " : "< ") + number(upper);
  return std::string(lower_inclusive ? "[" : "(") + number(lower) + ", " + number(upper) + (upper_inclusive ? "]" : ")");
}

std::string KeySpec::expected() const
{
  const std::string in_unit = unit == "-" || unit.empty() ? "" : " (" + unit + ")";
  switch (kind) {
    case ValueKind::Real: {
      const std::string range = bounds.describe();
      return "expected a finite number" + (range == "any" ? "" : (range[0] == '[' || range[0] == '(' ? " in " : " ") + range) + in_unit;
    }
    case ValueKind::Integer: return "expected an integer in " + bounds.describe(true) + in_unit;
    case ValueKind::Boolean: return "expected true or false";
    case ValueKind::String: return "expected a string";
    case ValueKind::Vector3: return "expected an array of 3 finite numbers" + in_unit;
    case ValueKind::Choice: {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
      return "expected one of " + list;
    }
  }
  return "";
}

std::string format_value(const SceneValue& value)
{
  struct Formatter {
    std::string operator()(double x) const
    {
      if (std::isnan(x)) return "nan";
      if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
      std::string text = shortest(x);
      // TOML needs a '.' or an exponent to read the number back as a float.
      if (text.find_first_of(".e") == std::string::npos) text += ".0";
      return text;
    }
    std::string operator()(std::int64_t x) const { return std::to_string(x); }
    std::string operator()(bool x) const { return x ? "true" : "false"; }
    std::string operator()(const std::string& x) const
    {
      std::string quoted = "\"";
      for (char c : x) {
        if (c == '"' || c == '\\') quoted += '\\';
        quoted += c;
      }
      return quoted + "\"";
    }
    std::string operator()(const Vector3& x) const
    {
      return "[" + (*this)(x[0]) + ", " + (*this)(x[1]) + ", " + (*this)(x[2]) + "]";
    }
  };
  return std::visit(Formatter{}, value);
}

}  // namespace millsim::scene
