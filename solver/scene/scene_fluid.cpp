#include "scene_fluid.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace millsim::scene {

namespace {

const double pi = std::acos(-1.0);

// Given in the scene (or by --set), not filled in from the schema's default.
bool set_in_scene(const ResolvedScene& r, const std::string& path) { return r.has(path) && r.values.at(path).file != "default"; }

// The fluid filling the mill's chamber: no box, no faces; the time step's
// speed scale from the discs' rims and the inlet's plug.
void fill_mill(const ResolvedScene& r, const MillSettings& m, FluidSettings& f, SceneIssues& issues)
{
  f.fills_mill = true;
  for (const char* key : {"lower", "upper", "initial_velocity", "wall_condition", "smoothing", "free_surface_distance",
                          "volume_correction", "eulerian", "inflow.face"})
    if (set_in_scene(r, std::string("fluid.") + key))
      issues.fail(std::string("fluid.") + key,
                  "expected no fluid." + std::string(key) +
                      " with [mill]: the fluid fills the chamber and runs full, on fixed nodes, no slip on every wall, in through "
                      "the inlet patch (see docs/mill-fluid.md)");
  if (r.sections.count("fluid.outflow"))
    issues.fail("fluid.outflow", "expected no [fluid.outflow] with [mill]: the mill's outlet patch in the lid is always open");
  if (r.sections.count("fluid.inflow")) f.inflow_rate = r.real("fluid.inflow.rate");
  const double chamber = pi / 4 * (m.chamber_diameter * m.chamber_diameter - m.shaft_diameter * m.shaft_diameter) * m.chamber_height;
  // 2e7 nodes need some 40 GB: more is a unit mistake, not a scene.
  if (chamber / std::pow(f.node_spacing, 3) > 2e7)
    issues.fail("fluid.node_spacing", "expected at most 2e7 nodes in the chamber, not " +
                                          format_value(chamber / std::pow(f.node_spacing, 3)) + " (check the units: m)");
  const bool spacing_fits = f.node_spacing < 0.5 * (m.chamber_diameter - m.disc_diameter);
  if (!spacing_fits)
    issues.fail("fluid.node_spacing", "expected less than the gap between the discs and the casing (" +
                                          format_value(0.5 * (m.chamber_diameter - m.disc_diameter)) + " m)");
  // The flow goes through the chamber's nodes within the inlet and outlet
  // circles (revolved_chamber.cpp): on the floor and the lid the rings are at
  // most a spacing apart, and their nodes a spacing along them, jittered by a
  // fifth, so a circle of diameter 2·node_spacing always holds one; a
  // narrower one may hold none and carry no flow. (Not asked of a spacing
  // already refused: the spacing is the mistake then.)
  for (const auto& [patch, used] : {std::pair{"mill.inlet_diameter", f.inflow_rate > 0}, std::pair{"mill.outlet_diameter", true}})
    if (spacing_fits && used && !(r.real(patch) >= 2 * f.node_spacing))
      issues.fail(patch, "expected at least 2·fluid.node_spacing = " + format_value(2 * f.node_spacing) +
                             " m: a narrower patch may hold no fluid node to carry the flow");
  const double rim = m.agitator.speed_rpm * 2 * pi / 60 * m.disc_diameter / 2;
  const double plug = f.inflow_rate / (pi / 4 * m.inlet_diameter * m.inlet_diameter);
  f.speed_scale = std::max(rim, plug);
}

}  // namespace

FluidSettings fluid_settings(const ResolvedScene& r, const std::optional<Box>& domain, const std::optional<MillSettings>& mill,
                             const Vector3& gravity, SceneIssues& issues)
{
  FluidSettings f{};
  f.cross = r.text("fluid.model") == "cross";
  f.density = r.real("fluid.density");
  f.viscosity = r.real("fluid.viscosity");
  std::string missing;  // one message for the Cross law's keys
  for (const char* key : {"viscosity_infinity", "time_constant", "rate_index"}) {
    const std::string path = std::string("fluid.") + key;
    if (!f.cross)
      issues.only_for(path, "for model = \"cross\"");
    else if (!r.has(path))
      missing += (missing.empty() ? "" : ", ") + path;
  }
  if (!missing.empty())
    issues.missing(missing.substr(0, missing.find(',')),
                   "expected a value for model = \"cross\" (missing: " + missing +
                       "; paper Table 1, slurry: viscosity_infinity 0.006, time_constant 0.579, rate_index 1.331)");
  if (f.cross && r.has("fluid.viscosity_infinity")) {
    f.viscosity_infinity = r.real("fluid.viscosity_infinity");
    if (!(f.viscosity_infinity < f.viscosity))
      issues.fail("fluid.viscosity_infinity", "expected less than fluid.viscosity (the zero-shear μ0)");
  }
  if (f.cross && r.has("fluid.time_constant")) f.time_constant = r.real("fluid.time_constant");
  f.rate_index = f.cross && r.has("fluid.rate_index") ? r.real("fluid.rate_index") : 1.0;
  f.node_spacing = r.real("fluid.node_spacing");
  f.initial_velocity = r.vector3("fluid.initial_velocity");
  f.slip_walls = r.text("fluid.wall_condition") == "slip";
  f.courant = r.real("fluid.courant");
  f.alpha = r.real("fluid.alpha");
  f.smoothing = r.real("fluid.smoothing");
  f.free_surface_distance = r.real("fluid.free_surface_distance");
  f.volume_correction = std::get<bool>(r.values.at("fluid.volume_correction").value);
  f.pressure_solver = r.text("fluid.pressure_solver");
  f.eulerian = std::get<bool>(r.values.at("fluid.eulerian").value);
  f.inflow_rate = 0;
  // What the fluid cannot meet yet: each comes with a later issue.
  if (r.sections.count("particles"))
    issues.fail("particles", "expected no [particles] with [fluid]: the coupling of beads and fluid is not built yet");
  for (const char* walls : {"mesh_walls", "plane_walls", "cylinder_walls"})
    if (!r.table_names(walls).empty())
      issues.fail(walls, std::string("expected no [") + walls + ".NAME] with [fluid]: the fluid's walls are the faces of [domain] or the mill");
  if (set_in_scene(r, "domain.wall_material"))
    issues.fail("domain.wall_material", "expected no domain.wall_material with [fluid]: the domain's faces are the fluid's walls, "
                                        "with fluid.wall_condition, and no particle meets them");
  if (mill) {
    fill_mill(r, *mill, f, issues);
    return f;
  }
  if (!r.has("fluid.lower") || !r.has("fluid.upper")) {
    issues.missing(r.has("fluid.lower") ? "fluid.upper" : "fluid.lower",
                   "expected fluid.lower and fluid.upper, the corners of the fluid box (m) without [mill]");
    f.speed_scale = std::numeric_limits<double>::quiet_NaN();  // unknown: no time step either
    return f;
  }
  f.region = {r.vector3("fluid.lower"), r.vector3("fluid.upper")};
  for (const char* section : {"inflow", "outflow"}) {
    const std::string p = std::string("fluid.") + section;
    if (!r.sections.count(p)) continue;
    if (!r.has(p + ".face")) {
      issues.missing(p + ".face", "expected one of x_min, x_max, y_min, y_max, z_min, z_max: the domain face (without [mill])");
      continue;
    }
    const std::string& name = r.text(p + ".face");
    const BoxFace face{name[0] - 'x', name.substr(2) == "max"};
    if (!f.eulerian)
      issues.fail(p + ".face",
                  "expected fluid.eulerian = true: a Lagrangian fluid cannot take inflow or outflow yet (nodes would have to be "
                  "created and removed)");
    else if (domain) {
      const double wall = face.upper ? domain->upper[face.axis] : domain->lower[face.axis];
      const double fluid = face.upper ? f.region.upper[face.axis] : f.region.lower[face.axis];
      if (fluid != wall)
        issues.fail(p + ".face", "expected a face the fluid box touches: the fluid ends at " + format_value(fluid) +
                                     " m there, the domain at " + format_value(wall) + " m");
    }
    (section[0] == 'i' ? f.inflow_face : f.outflow_face) = face;
  }
  if (r.sections.count("fluid.inflow")) f.inflow_rate = r.real("fluid.inflow.rate");
  if (f.inflow_face && f.outflow_face && f.inflow_face->axis == f.outflow_face->axis &&
      f.inflow_face->upper == f.outflow_face->upper)
    issues.fail("fluid.outflow.face", "expected another face than fluid.inflow.face");

  // Lattice nodes per side: the spacing is fitted to each side (the
  // nearest whole number of cells, pfem/fluid_box), so each side must be
  // at least one spacing long.
  double nodes = 1;
  bool sides_fit = true;
  for (int k = 0; k < 3; ++k) {
    const double side = f.region.upper[k] - f.region.lower[k];
    if (!(side >= f.node_spacing * (1 - 1e-9))) sides_fit = false;
    nodes *= std::round(side / f.node_spacing) + 1;
  }
  if (!sides_fit)
    issues.fail("fluid.upper",
                "expected every side of the fluid box at least fluid.node_spacing (" + format_value(f.node_spacing) + " m) long");
  // 2e7 nodes need some 40 GB: more is a unit mistake, not a scene.
  else if (nodes > 2e7)
    issues.fail("fluid.node_spacing",
                "expected at most 2e7 nodes in the fluid box, not " + format_value(nodes) + " (check the units: m)");
  if (!domain) {
    if (!r.sections.count("domain")) issues.missing("domain", "expected a table [domain]: its faces are the fluid's walls");
  } else {
    const Box& d = *domain;
    for (int k = 0; k < 3; ++k)
      if (f.region.lower[k] < d.lower[k] || f.region.upper[k] > d.upper[k]) {
        issues.fail("fluid.upper",
                    "expected the fluid box inside the domain [" + format_value(d.lower) + ", " + format_value(d.upper) + "]");
        break;
      }
  }
  const Vector3& v = f.initial_velocity;
  const Vector3& g = gravity;
  const double g_norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  double height = 0;  // of the fluid box along g
  for (int k = 0; k < 3; ++k) height += std::abs(g[k]) / std::max(g_norm, 1e-300) * (f.region.upper[k] - f.region.lower[k]);
  f.speed_scale = std::max(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), std::sqrt(2 * g_norm * height));
  return f;
}

std::optional<double> fluid_time_step(const ResolvedScene& r, const FluidSettings& f, bool given, SceneIssues& issues)
{
  if (std::isnan(f.speed_scale)) return std::nullopt;  // the fluid is incomplete, and that is reported
  const double limit = f.speed_scale > 0 ? f.node_spacing / f.speed_scale : std::numeric_limits<double>::infinity();
  if (given) {
    const double step = r.real("simulation.time_step");
    if (step > limit && !std::get<bool>(r.values.at("simulation.force_time_step").value)) {
      issues.fail(
          "simulation.time_step",
          "expected a time step of at most " + format_value(limit) + " s, fluid.node_spacing over the fluid's speed scale " +
              format_value(f.speed_scale) +
              (f.fills_mill ? " m/s (the discs' rim speed, or the inlet's plug speed)"
                            : " m/s (free fall over its height, or its initial speed)") +
              "; set simulation.force_time_step = true to run anyway");
      return std::nullopt;
    }
    return step;
  }
  if (f.speed_scale > 0) return f.courant * limit;
  issues.missing(
      "simulation.time_step",
      "expected a finite number > 0 (s): the fluid is at rest without gravity, so no step can be derived from fluid.courant");
  return std::nullopt;
}

}  // namespace millsim::scene
