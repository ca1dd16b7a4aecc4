#pragma once
// A validated scene: the resolved key/value table (every default filled in,
// every value checked) and the typed view of it that the solver uses.

#include "scene_schema.hpp"
#include "solver/errors.hpp"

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
  // The problem with the value at `path`, named with the file and line it
  // came from (a default: the scene file); a table the scene has is shown as
  // {table}, and a path with neither value nor table as missing.
  InputIssue issue(const std::string& path, std::string problem) const;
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

// Friction and damping of one pair of materials (symmetric table).
struct PairProperties {
  double sliding_friction;
  double rolling_friction;
  double damping_ratio;
};

struct PlaneWall {
  std::string name;
  Vector3 point;   // m
  Vector3 normal;  // unit, towards the particles
  int material;
};

struct CylinderWall {
  std::string name;
  Vector3 point;  // m, on the axis
  Vector3 axis;   // unit
  double radius;  // m
  bool media_inside;
  int material;
};

// Prescribed rotation of a part: at rest until start_time, then a linear ramp
// over ramp_time to speed_rpm, then constant.
struct PartRotation {
  double speed_rpm = 0;
  double ramp_time = 0;   // s
  double start_time = 0;  // s
  Vector3 axis_point{0, 0, 0};  // m
  Vector3 axis{0, 0, 1};        // unit
  double angular_velocity(double t) const;  // rad/s at time t
  double angle(double t) const;             // rad turned by time t
  bool turns() const { return speed_rpm > 0; }
};

// The simplified HIG5 ([mill]); dimensions in m.
struct MillSettings {
  Vector3 base_center;
  double chamber_diameter, chamber_height, shaft_diameter, disc_diameter, disc_thickness;
  int disc_count;
  double disc_spacing, bottom_clearance, element_size, inlet_diameter, outlet_diameter;
  int material;
  PartRotation agitator;
};

struct MeshWallSettings {
  std::string name;
  std::string file;  // as resolved against the scene file's folder
  double scale;
  int material;
  PartRotation rotation;
};

struct SizeComponent {
  std::string name;
  bool gaussian;         // else uniform
  double diameter_min;   // m
  double diameter_max;   // m
  double mean_diameter;  // m (Gaussian)
  double std_diameter;   // m (Gaussian)
  double mass_fraction;
};

struct Region {
  bool cylinder = false;
  Box box{};                // shape = box
  Vector3 base_center{};    // shape = cylinder, vertical axis
  double height = 0;
  double inner_radius = 0;
  double outer_radius = 0;
  double volume() const;    // m³
  Box bounding_box() const;
};

struct ParticleBlock {
  int material;
  std::optional<std::int64_t> count;
  std::optional<double> mass;  // kg
  Vector3 initial_velocity;    // m/s
  double velocity_spread;      // m/s, half-width of the uniform random components
  double initial_size_ratio;   // diameters at t = 0 over the drawn ones
  double growth_time;          // s, to full size
  // An earlier run directory, absolute: start from its last frame instead of inserting.
  std::optional<std::string> restart_from;
  // Diameter ratio to full size at time t: initial_size_ratio, growing
  // linearly to 1 at growth_time.
  double size_ratio(double t) const;
  Region region;
  std::vector<SizeComponent> sizes;
  double smallest_diameter() const;
  double largest_diameter() const;
};

struct ContactSettings {
  double stiffness_scale;
  std::optional<double> normal_stiffness;  // N/m
  double tangential_stiffness_ratio;
  double tangential_damping_ratio;
  double skin_ratio;
  double max_overlap_ratio;
};

struct SpectrumSettings {
  double lowest_energy;  // J
  double bins_per_decade;
  int decades;
};

// A face of the domain box: axis 0..2 (x, y, z), upper or lower side.
struct BoxFace {
  int axis = 0;
  bool upper = false;
};

// The PFEM fluid ([fluid]): its material, the box it fills at t = 0, and
// how it meets the domain's faces; or, with [mill], the chamber it fills.
struct FluidSettings {
  bool fills_mill;            // the mill's chamber (region, the faces and the box's options unused)
  bool cross;                 // else Newtonian
  double density;             // kg/m³
  double viscosity;           // Pa·s, μ (Newtonian) or μ0 (Cross)
  double viscosity_infinity;  // Pa·s (Cross)
  double time_constant;       // s (Cross)
  double rate_index;          // - (Cross)
  double node_spacing;        // m
  Box region;
  Vector3 initial_velocity;   // m/s
  bool slip_walls;            // else no slip
  double courant;
  double alpha;
  double smoothing;           // of the way to the neighbours' mean, per step
  double free_surface_distance;  // of a face size (FluidDomainSettings); 0: p held at the surface nodes
  bool volume_correction;
  bool eulerian;              // every node fixed
  std::optional<BoxFace> inflow_face, outflow_face;
  double inflow_rate;         // m³/s (through a face, or the mill's inlet patch)
  std::string pressure_solver;  // fluid.pressure_solver: "multigrid", "conjugate_gradients" or "cholmod"
  // U of the time step's estimate, m/s: max(|initial_velocity|, √(2·|g|·H)),
  // or in a mill the larger of the discs' rim speed and the inlet's plug speed.
  // NaN when the box is incomplete (reported; no step then).
  double speed_scale;
};

struct Scene {
  ResolvedScene resolved;
  double end_time;             // s
  double time_step;            // s, given or from time_step_factor
  Vector3 gravity;             // m/s²
  std::int64_t seed;
  std::int64_t check_interval;  // steps
  double max_speed;            // m/s
  double output_interval;      // s
  double progress_interval;    // s (wall clock)
  std::optional<Box> domain;
  std::optional<int> domain_wall_material;
  ContactSettings contact;
  SpectrumSettings spectrum;
  std::vector<Material> materials;
  std::vector<std::vector<PairProperties>> pairs;  // [material][material]
  std::vector<PlaneWall> plane_walls;
  std::vector<CylinderWall> cylinder_walls;
  std::optional<MillSettings> mill;
  std::vector<MeshWallSettings> mesh_walls;
  double power_window_start;  // s
  double wear_coefficient;    // k/H, 1/Pa
  std::optional<ParticleBlock> particles;
  std::optional<FluidSettings> fluid;

  long long step_count() const;          // steps to reach end_time
  long long steps_per_output() const;    // output every this many steps
  // Stiffness factor s = κ·K·r of a sphere of the material (or 2·k_n when the
  // stiffness is given directly), N/m.
  double stiffness_factor(int material, double radius) const;
  // Bounds on the contact time scale over every sphere the size
  // distribution allows: min √(m/s), s.
  double smallest_mass_stiffness_time() const;
};

// Parse, apply the --set overrides ("key.path=value"), validate and type the
// scene. Throws InputError listing every problem found, one line each.
Scene load_scene(const std::string& file, const std::vector<std::string>& overrides = {});

// The resolved scene as TOML (schema order, units in comments); reads back
// into the same scene.
std::string resolved_scene_toml(const ResolvedScene& scene, const std::string& version);

// docs/scene-reference.md, generated from the schema.
std::string scene_reference_markdown();

}  // namespace millsim::scene
