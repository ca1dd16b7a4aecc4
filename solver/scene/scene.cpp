// The typed scene and the checks that involve more than one key.

#include "scene.hpp"

#include "scene_fluid.hpp"
#include "scene_issues.hpp"
#include "scene_validation.hpp"
#include "solver/errors.hpp"

#include <algorithm>
#include <filesystem>
#include <cmath>

namespace millsim::scene {

double ResolvedScene::real(const std::string& path) const { return std::get<double>(values.at(path).value); }
std::int64_t ResolvedScene::integer(const std::string& path) const { return std::get<std::int64_t>(values.at(path).value); }
const std::string& ResolvedScene::text(const std::string& path) const { return std::get<std::string>(values.at(path).value); }
Vector3 ResolvedScene::vector3(const std::string& path) const { return std::get<Vector3>(values.at(path).value); }

InputIssue ResolvedScene::issue(const std::string& path, std::string problem) const
{
  const auto it = values.find(path);
  if (it != values.end())
    return {it->second.file == "default" ? file : it->second.file, it->second.line, path, format_value(it->second.value), std::move(problem)};
  const bool table = std::any_of(sections.begin(), sections.end(), [&](const std::string& s) { return s == path || s.rfind(path + ".", 0) == 0; });
  return {file, 0, path, table ? "{table}" : "", std::move(problem)};
}

std::vector<std::string> ResolvedScene::table_names(const std::string& section) const
{
  std::vector<std::string> names;
  const std::string prefix = section + ".";
  for (const auto& path : sections)
    if (path.rfind(prefix, 0) == 0 && path.find('.', prefix.size()) == std::string::npos) names.push_back(path.substr(prefix.size()));
  return names;
}

double Region::volume() const
{
  if (cylinder) return M_PI * (outer_radius * outer_radius - inner_radius * inner_radius) * height;
  return (box.upper[0] - box.lower[0]) * (box.upper[1] - box.lower[1]) * (box.upper[2] - box.lower[2]);
}

Box Region::bounding_box() const
{
  if (!cylinder) return box;
  return {{base_center[0] - outer_radius, base_center[1] - outer_radius, base_center[2]},
          {base_center[0] + outer_radius, base_center[1] + outer_radius, base_center[2] + height}};
}

double ParticleBlock::smallest_diameter() const
{
  double d = sizes.front().diameter_min;
  for (const auto& c : sizes) d = std::min(d, c.diameter_min);
  return d;
}

double ParticleBlock::largest_diameter() const
{
  double d = sizes.front().diameter_max;
  for (const auto& c : sizes) d = std::max(d, c.diameter_max);
  return d;
}

long long Scene::step_count() const
{
  // The relative slack keeps end_time = n·time_step (in decimal) at n steps
  // despite binary round-off in the division.
  return static_cast<long long>(std::ceil(end_time / time_step * (1 - 1e-12)));
}

long long Scene::steps_per_output() const
{
  return std::max(1LL, static_cast<long long>(std::llround(output_interval / time_step)));
}

double Scene::stiffness_factor(int material, double radius) const
{
  if (contact.normal_stiffness) return 2 * *contact.normal_stiffness;
  const Material& m = materials[material];
  const double bulk_modulus = m.youngs_modulus / (3 * (1 - 2 * m.poisson_ratio));
  return contact.stiffness_scale * bulk_modulus * radius;
}

double Scene::smallest_mass_stiffness_time() const
{
  // m/s ∝ d³/d (or d³ for a given stiffness) grows with d: the smallest
  // diameter gives the smallest √(m/s).
  const double r = 0.5 * particles->smallest_diameter();
  const double m = materials[particles->material].density * 4.0 / 3.0 * M_PI * r * r * r;
  return std::sqrt(m / stiffness_factor(particles->material, r));
}

namespace {

Vector3 unit(const Vector3& v)
{
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

bool is_zero(const Vector3& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

class SceneBuilder {
public:
  explicit SceneBuilder(ResolvedScene resolved) { scene_.resolved = std::move(resolved); }

  Scene build()
  {
    const ResolvedScene& r = scene_.resolved;
    scene_.end_time = r.real("simulation.end_time");
    scene_.gravity = r.vector3("simulation.gravity");
    scene_.seed = r.integer("simulation.seed");
    scene_.check_interval = r.integer("simulation.check_interval");
    scene_.max_speed = r.real("simulation.max_speed");
    scene_.output_interval = r.real("output.interval");
    scene_.progress_interval = r.real("output.progress_interval");
    scene_.contact = {r.real("contact.stiffness_scale"),
                      r.has("contact.normal_stiffness") ? std::optional<double>(r.real("contact.normal_stiffness")) : std::nullopt,
                      r.real("contact.tangential_stiffness_ratio"),
                      r.real("contact.tangential_damping_ratio"),
                      r.real("contact.skin_ratio"),
                      r.real("contact.max_overlap_ratio")};
    scene_.spectrum = {r.real("spectrum.lowest_energy"), r.real("spectrum.bins_per_decade"),
                       static_cast<int>(r.integer("spectrum.decades"))};

    for (const auto& name : r.table_names("materials")) {
      const std::string p = "materials." + name + ".";
      scene_.materials.push_back({name, r.real(p + "density"), r.real(p + "youngs_modulus"), r.real(p + "poisson_ratio"),
                                  r.real(p + "sliding_friction"), r.real(p + "rolling_friction"), r.real(p + "damping_ratio")});
    }
    build_pairs();

    if (r.sections.count("domain")) {
      const Box box{r.vector3("domain.lower"), r.vector3("domain.upper")};
      const bool finite_size = std::isfinite(box.upper[0] - box.lower[0]) && std::isfinite(box.upper[1] - box.lower[1]) &&
                               std::isfinite(box.upper[2] - box.lower[2]);
      if (!(box.upper[0] > box.lower[0] && box.upper[1] > box.lower[1] && box.upper[2] > box.lower[2]))
        issues_.fail("domain.upper", "expected every component above domain.lower " + format_value(box.lower));
      else if (!finite_size)
        issues_.fail("domain.upper", "expected a box of finite size (upper − lower overflows)");
      else
        scene_.domain = box;
      if (r.has("domain.wall_material")) scene_.domain_wall_material = material_index("domain.wall_material");
    }
    for (const auto& name : r.table_names("plane_walls")) {
      const std::string p = "plane_walls." + name + ".";
      const Vector3 normal = r.vector3(p + "normal");
      if (is_zero(normal)) issues_.fail(p + "normal", "expected a non-zero vector");
      scene_.plane_walls.push_back({name, r.vector3(p + "point"), is_zero(normal) ? normal : unit(normal), material_index(p + "material")});
    }
    for (const auto& name : r.table_names("cylinder_walls")) {
      const std::string p = "cylinder_walls." + name + ".";
      const Vector3 axis = r.vector3(p + "axis");
      if (is_zero(axis)) issues_.fail(p + "axis", "expected a non-zero vector");
      scene_.cylinder_walls.push_back({name, r.vector3(p + "point"), is_zero(axis) ? axis : unit(axis), r.real(p + "radius"),
                                       std::get<bool>(r.values.at(p + "media_inside").value), material_index(p + "material")});
    }
    build_mesh_parts();
    if (r.sections.count("particles")) build_particles();
    if (r.sections.count("fluid")) scene_.fluid = fluid_settings(r, scene_.domain, scene_.mill, scene_.gravity, issues_);
    build_time_step();
    if (!issues_.empty()) throw InputError(issues_.list());
    return std::move(scene_);
  }

private:
  PartRotation rotation(const std::string& p, const Vector3& axis_point, const Vector3& axis)
  {
    const ResolvedScene& r = scene_.resolved;
    if (is_zero(axis)) issues_.fail(p + "axis", "expected a non-zero vector");
    return {r.real(p + "speed_rpm"), r.real(p + "ramp_time"), r.real(p + "start_time"), axis_point, is_zero(axis) ? axis : unit(axis)};
  }

  void build_mesh_parts()
  {
    const ResolvedScene& r = scene_.resolved;
    double latest_ramp_end = 0;
    if (r.sections.count("mill")) {
      const Vector3 base = r.vector3("mill.base_center");
      MillSettings m{base,
                     r.real("mill.chamber_diameter"),
                     r.real("mill.chamber_height"),
                     r.real("mill.shaft_diameter"),
                     r.real("mill.disc_diameter"),
                     r.real("mill.disc_thickness"),
                     static_cast<int>(r.integer("mill.disc_count")),
                     r.real("mill.disc_spacing"),
                     r.real("mill.bottom_clearance"),
                     r.real("mill.element_size"),
                     r.real("mill.inlet_diameter"),
                     r.real("mill.outlet_diameter"),
                     material_index("mill.material"),
                     rotation("mill.", base, {0, 0, 1})};
      if (!(m.disc_diameter < m.chamber_diameter)) issues_.fail("mill.disc_diameter", "expected less than mill.chamber_diameter");
      if (!(m.shaft_diameter < m.disc_diameter)) issues_.fail("mill.shaft_diameter", "expected less than mill.disc_diameter");
      if (m.disc_count > 1 && !(m.disc_thickness < m.disc_spacing)) issues_.fail("mill.disc_thickness", "expected less than mill.disc_spacing");
      if (!(m.bottom_clearance + (m.disc_count - 1) * m.disc_spacing + m.disc_thickness < m.chamber_height))
        issues_.fail("mill.chamber_height", "expected above the top disc (bottom_clearance + (disc_count − 1)·disc_spacing + disc_thickness)");
      // Each patch is a circle centred halfway between shaft and casing, in
      // the floor (inlet) and the lid (outlet): it must fit in that annulus.
      const double annulus = 0.5 * (m.chamber_diameter - m.shaft_diameter);
      for (const char* patch : {"mill.inlet_diameter", "mill.outlet_diameter"})
        if (!(r.real(patch) <= annulus))
          issues_.fail(patch, "expected at most (chamber_diameter − shaft_diameter)/2 = " + format_value(annulus) +
                                  " m: the patch is centred halfway between shaft and casing and must fit between them");
      latest_ramp_end = std::max(latest_ramp_end, m.agitator.start_time + m.agitator.ramp_time);
      scene_.mill = m;
    }
    const std::filesystem::path folder = std::filesystem::path(r.file).parent_path();
    for (const auto& name : r.table_names("mesh_walls")) {
      const std::string p = "mesh_walls." + name + ".";
      std::filesystem::path file = r.text(p + "file");
      if (file.is_relative()) file = folder / file;
      // The resolved scene (a run directory's scene.toml) names the file
      // absolutely, so that it reads back from anywhere.
      if (std::filesystem::exists(file)) {
        file = std::filesystem::absolute(file).lexically_normal();
        scene_.resolved.values.at(p + "file").value = file.string();
      }
      MeshWallSettings w{name, file.string(), r.real(p + "scale"), material_index(p + "material"),
                         rotation(p, r.vector3(p + "axis_point"), r.vector3(p + "axis"))};
      if (!std::filesystem::exists(file)) issues_.fail(p + "file", "expected an existing STL file; " + file.string() + " does not exist");
      if (w.rotation.turns()) latest_ramp_end = std::max(latest_ramp_end, w.rotation.start_time + w.rotation.ramp_time);
      scene_.mesh_walls.push_back(std::move(w));
    }
    scene_.power_window_start = r.has("power.window_start") ? r.real("power.window_start") : latest_ramp_end;
    if (scene_.power_window_start >= scene_.end_time && (scene_.mill || !scene_.mesh_walls.empty()))
      issues_.fail(r.has("power.window_start") ? "power.window_start" : "simulation.end_time",
           "expected the steady window [power.window_start, simulation.end_time] to be non-empty (window_start " +
               format_value(scene_.power_window_start) + " s)");
    scene_.wear_coefficient = r.real("wear.coefficient");
  }


  std::string material_list() const
  {
    std::string known;
    for (const auto& m : scene_.materials) known += (known.empty() ? "" : ", ") + m.name;
    return known;
  }

  int find_material(const std::string& name) const
  {
    for (std::size_t i = 0; i < scene_.materials.size(); ++i)
      if (scene_.materials[i].name == name) return static_cast<int>(i);
    return -1;
  }

  int material_index(const std::string& path)
  {
    const int index = find_material(scene_.resolved.text(path));
    if (index < 0) issues_.fail(path, material_problem());
    return std::max(index, 0);
  }

  std::string material_problem() const
  {
    const std::string known = material_list();
    return known.empty() ? "expected the name of a [materials.NAME] table, and the scene has none"
                         : "expected the name of a [materials.NAME] table: " + known;
  }

  // Pair defaults: the mean of the two materials' values; [pairs.*] override.
  void build_pairs()
  {
    const ResolvedScene& r = scene_.resolved;
    const auto& m = scene_.materials;
    scene_.pairs.assign(m.size(), std::vector<PairProperties>(m.size()));
    for (std::size_t a = 0; a < m.size(); ++a)
      for (std::size_t b = 0; b < m.size(); ++b)
        scene_.pairs[a][b] = {0.5 * (m[a].sliding_friction + m[b].sliding_friction), 0.5 * (m[a].rolling_friction + m[b].rolling_friction),
                              0.5 * (m[a].damping_ratio + m[b].damping_ratio)};
    std::set<std::pair<int, int>> seen;
    for (const auto& name : r.table_names("pairs")) {
      const std::string p = "pairs." + name + ".";
      const NamePair names = std::get<NamePair>(r.values.at(p + "materials").value);
      const int a = find_material(names[0]), b = find_material(names[1]);
      if (a < 0 || b < 0) {
        issues_.fail(p + "materials", material_problem());
        continue;
      }
      if (!seen.insert({std::min(a, b), std::max(a, b)}).second) {
        issues_.fail(p + "materials", "expected a pair no other [pairs.NAME] table names");
        continue;
      }
      PairProperties& pair = scene_.pairs[a][b];
      if (r.has(p + "sliding_friction")) pair.sliding_friction = r.real(p + "sliding_friction");
      if (r.has(p + "rolling_friction")) pair.rolling_friction = r.real(p + "rolling_friction");
      if (r.has(p + "damping_ratio")) pair.damping_ratio = r.real(p + "damping_ratio");
      scene_.pairs[b][a] = pair;
    }
  }



  void build_particles()
  {
    const ResolvedScene& r = scene_.resolved;
    ParticleBlock block{};
    block.material = material_index("particles.material");
    if (r.has("particles.restart_from")) {
      // As mesh files: resolved absolutely, so the run's scene.toml reads back from anywhere.
      std::filesystem::path run = r.text("particles.restart_from");
      if (run.is_relative()) run = std::filesystem::path(r.file).parent_path() / run;
      if (!std::filesystem::exists(run / "results.h5") || !std::filesystem::exists(run / "scene.toml")) {
        issues_.fail("particles.restart_from", "expected a run directory of millsim (with results.h5 and scene.toml); " + run.string() +
                                           " has none");
      } else {
        run = std::filesystem::absolute(run).lexically_normal();
        scene_.resolved.values.at("particles.restart_from").value = run.string();
        block.restart_from = run.string();
      }
      if (r.real("particles.initial_size_ratio") != 1)
        issues_.fail("particles.initial_size_ratio", "expected 1 with particles.restart_from: the saved particles have their sizes");
    } else if (r.has("particles.count") == r.has("particles.mass")) {
      issues_.fail(r.has("particles.count") ? "particles.mass" : "particles.count", "expected exactly one of particles.count and particles.mass");
    } else if (r.has("particles.count")) {
      block.count = r.integer("particles.count");
    } else {
      block.mass = r.real("particles.mass");
    }
    block.initial_velocity = r.vector3("particles.initial_velocity");
    block.velocity_spread = r.real("particles.velocity_spread");
    block.initial_size_ratio = r.real("particles.initial_size_ratio");
    block.growth_time = r.real("particles.growth_time");
    if (block.initial_size_ratio < 1 && !(block.growth_time > 0))
      issues_.fail("particles.growth_time", "expected a positive time when particles.initial_size_ratio is below 1");

    Region& region = block.region;
    if (!r.has("particles.restart_from") && !r.sections.count("particles.region"))
      issues_.missing("particles.region", "expected a table [particles.region] (or particles.restart_from)");
    region.cylinder = r.has("particles.region.shape") && r.text("particles.region.shape") == "cylinder";
    if (!r.sections.count("particles.region")) {
      // A saved bed: nothing to insert.
    } else if (region.cylinder) {
      for (const char* key : {"lower", "upper"}) issues_.only_for(std::string("particles.region.") + key, "for shape = \"box\"");
      for (const char* key : {"base_center", "height", "outer_radius"})
        issues_.require(std::string("particles.region.") + key, "a value for shape = \"cylinder\"");
      if (r.has("particles.region.base_center")) region.base_center = r.vector3("particles.region.base_center");
      if (r.has("particles.region.height")) region.height = r.real("particles.region.height");
      if (r.has("particles.region.outer_radius")) region.outer_radius = r.real("particles.region.outer_radius");
      region.inner_radius = r.has("particles.region.inner_radius") ? r.real("particles.region.inner_radius") : 0.0;
      if (region.outer_radius > 0 && region.inner_radius >= region.outer_radius)
        issues_.fail("particles.region.inner_radius", "expected less than particles.region.outer_radius");
    } else {
      for (const char* key : {"base_center", "height", "outer_radius", "inner_radius"})
        issues_.only_for(std::string("particles.region.") + key, "for shape = \"cylinder\"");
      for (const char* key : {"lower", "upper"}) issues_.require(std::string("particles.region.") + key, "a value for shape = \"box\"");
      if (r.has("particles.region.lower") && r.has("particles.region.upper")) {
        region.box = {r.vector3("particles.region.lower"), r.vector3("particles.region.upper")};
        if (!(region.box.upper[0] > region.box.lower[0] && region.box.upper[1] > region.box.lower[1] && region.box.upper[2] > region.box.lower[2]))
          issues_.fail("particles.region.upper", "expected every component above particles.region.lower " + format_value(region.box.lower));
      }
    }

    double fractions = 0;
    for (const auto& name : r.table_names("particles.sizes")) {
      const std::string p = "particles.sizes." + name + ".";
      SizeComponent c{};
      c.name = name;
      c.gaussian = r.text(p + "distribution") == "gaussian";
      c.diameter_min = r.real(p + "diameter_min");
      c.diameter_max = r.real(p + "diameter_max");
      if (c.diameter_max < c.diameter_min) issues_.fail(p + "diameter_max", "expected at least " + p + "diameter_min");
      if (c.gaussian) {
        c.mean_diameter = r.has(p + "mean_diameter") ? r.real(p + "mean_diameter") : 0.5 * (c.diameter_min + c.diameter_max);
        c.std_diameter = r.has(p + "std_diameter") ? r.real(p + "std_diameter") : (c.diameter_max - c.diameter_min) / 6;
      } else {
        issues_.only_for(p + "mean_diameter", "for distribution = \"gaussian\"");
        issues_.only_for(p + "std_diameter", "for distribution = \"gaussian\"");
      }
      c.mass_fraction = r.real(p + "mass_fraction");
      fractions += c.mass_fraction;
      block.sizes.push_back(c);
    }
    if (block.sizes.empty()) {
      issues_.missing("particles.sizes", "expected at least one table [particles.sizes.NAME]");
      return;
    }
    // 1e-9: fractions written with a few decimals add up to 1 to round-off.
    if (std::abs(fractions - 1) > 1e-9) {
      const std::string first = "particles.sizes." + block.sizes.front().name + ".mass_fraction";
      issues_.fail(first, "expected the mass fractions of particles.sizes to add up to 1, not " + format_value(fractions));
    }

    if (!scene_.domain) {
      if (!r.sections.count("domain")) issues_.missing("domain", "expected a table [domain]: a scene with particles needs one");
    } else if (r.sections.count("particles.region")) {
      const Box& d = *scene_.domain;
      const Box b = region.bounding_box();
      for (int k = 0; k < 3; ++k) {
        if (b.lower[k] < d.lower[k] || b.upper[k] > d.upper[k]) {
          issues_.fail(region.cylinder ? "particles.region.base_center" : "particles.region.upper",
               "expected the region inside the domain [" + format_value(d.lower) + ", " + format_value(d.upper) + "]");
          break;
        }
      }
    }
    scene_.particles = block;
  }

  // Time step given, or c_t·min √(m/k) (paper Sec. 3.1, k = s/2). A given step
  // above the stability limit of one undamped-to-damped linear contact,
  // Δt < (2/ω)(√(1 + ζ²) − ζ) with ω² ≤ max s/m over every pair and wall
  // (a pair's k/m* is a weighted mean of its two particles' s/m), is refused.
  void build_time_step()
  {
    const ResolvedScene& r = scene_.resolved;
    const bool given = r.has("simulation.time_step"), factor = r.has("simulation.time_step_factor");
    if (given && factor) {
      issues_.fail("simulation.time_step_factor", "expected either simulation.time_step or simulation.time_step_factor, not both");
      return;
    }
    const bool can_derive = scene_.particles && issues_.empty();
    const bool fluid_only = scene_.fluid && !scene_.particles;
    if (fluid_only && !factor) {
      build_fluid_time_step(given);
      return;
    }
    if (!given && !factor) {
      issues_.missing("simulation.time_step", scene_.particles ? "expected simulation.time_step or simulation.time_step_factor"
                                                                : "expected a finite number > 0 (s); time_step_factor needs particles");
      return;
    }
    if (factor) {
      if (!scene_.particles) {
        issues_.fail("simulation.time_step_factor", "expected simulation.time_step instead: there are no particles to derive it from");
        return;
      }
      if (!can_derive) return;
      scene_.time_step = r.real("simulation.time_step_factor") * std::sqrt(2.0) * scene_.smallest_mass_stiffness_time();
    } else {
      scene_.time_step = r.real("simulation.time_step");
    }
    const std::string step_key = given ? "simulation.time_step" : "simulation.time_step_factor";
    if (can_derive && !std::get<bool>(r.values.at("simulation.force_time_step").value)) {
      double zeta = 0;
      for (const auto& row : scene_.pairs)
        for (const auto& p : row) zeta = std::max(zeta, p.damping_ratio);
      const double limit = 2 * scene_.smallest_mass_stiffness_time() * (std::sqrt(1 + zeta * zeta) - zeta);
      if (scene_.time_step > limit) {
        issues_.fail(step_key, "expected a time step of at most " + format_value(limit) + " s (time_step_factor " +
                           format_value(limit / (std::sqrt(2.0) * scene_.smallest_mass_stiffness_time())) +
                           "), the stability limit of the stiffest contact; set simulation.force_time_step = true to run anyway");
        return;
      }
    }
    check_step_count(step_key);
  }

  // The fluid's own step (scene_fluid.cpp), then the checks every step gets.
  void build_fluid_time_step(bool given)
  {
    if (const std::optional<double> step = fluid_time_step(scene_.resolved, *scene_.fluid, given, issues_)) {
      scene_.time_step = *step;
      check_step_count("simulation.time_step");
    }
  }

  void check_step_count(const std::string& step_key)
  {
    if (scene_.time_step > scene_.end_time)
      issues_.fail(step_key, "expected a time step of at most simulation.end_time (" + format_value(scene_.end_time) + " s)");
    else if (scene_.output_interval < scene_.time_step)
      issues_.fail("output.interval", "expected at least the time step (" + format_value(scene_.time_step) + " s)");
    // 1e12 steps would take years; a value that large is a unit mistake.
    else if (scene_.end_time / scene_.time_step > 1e12)
      issues_.fail(step_key, "expected end_time / time_step below 1e12 steps (check the units: seconds)");
  }

  Scene scene_{};
  SceneIssues issues_{scene_.resolved};
};

}  // namespace

Scene load_scene(const std::string& file, const std::vector<std::string>& overrides)
{
  return SceneBuilder(resolve_scene(file, overrides)).build();
}

}  // namespace millsim::scene

namespace millsim::scene {

double ParticleBlock::size_ratio(double t) const
{
  if (initial_size_ratio >= 1 || t >= growth_time) return 1;
  return initial_size_ratio + (1 - initial_size_ratio) * t / growth_time;
}

double PartRotation::angular_velocity(double t) const
{
  const double omega = speed_rpm * 2 * M_PI / 60;
  if (t <= start_time) return 0;
  if (t >= start_time + ramp_time) return omega;
  return omega * (t - start_time) / ramp_time;
}

double PartRotation::angle(double t) const
{
  const double omega = speed_rpm * 2 * M_PI / 60;
  if (t <= start_time) return 0;
  if (t <= start_time + ramp_time) return 0.5 * omega * (t - start_time) * (t - start_time) / ramp_time;
  return 0.5 * omega * ramp_time + omega * (t - start_time - ramp_time);
}

}  // namespace millsim::scene
