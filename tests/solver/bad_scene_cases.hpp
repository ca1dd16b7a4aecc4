#pragma once
// Every kind of bad scene input, each a small edit of one valid scene. Shared
// by the in-process validation tests and the `millsim check` process tests,
// so both cover the same list.

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace millsim::testing {

// Lines are numbered in comments so each case can state where its problem is.
inline const std::string valid_scene =
    "[simulation]\n"                        // 1
    "end_time = 1e-4\n"                     // 2
    "time_step = 1e-6\n"                    // 3
    "\n"                                    // 4
    "[materials.bead]\n"                    // 5
    "density = 3900.0\n"                    // 6
    "\n"                                    // 7
    "[particles]\n"                         // 8
    "material = \"bead\"\n"                 // 9
    "count = 8\n"                           // 10
    "\n"                                    // 11
    "[particles.region]\n"                  // 12
    "lower = [0.0, 0.0, 0.0]\n"             // 13
    "upper = [0.006, 0.006, 0.006]\n"       // 14
    "\n"                                    // 15
    "[particles.sizes.beads]\n"             // 16
    "diameter_min = 2e-3\n"                 // 17
    "diameter_max = 2e-3\n"                 // 18
    "\n"                                    // 19
    "[domain]\n"                            // 20
    "lower = [0.0, 0.0, 0.0]\n"             // 21
    "upper = [0.01, 0.01, 0.01]\n";         // 22

// Water at rest in a box (time step derived from fluid.courant).
inline const std::string valid_fluid_scene =
    "[simulation]\n"                        // 1
    "end_time = 0.01\n"                     // 2
    "\n"                                    // 3
    "[domain]\n"                            // 4
    "lower = [0.0, 0.0, 0.0]\n"             // 5
    "upper = [0.01, 0.01, 0.02]\n"          // 6
    "\n"                                    // 7
    "[fluid]\n"                             // 8
    "node_spacing = 0.0025\n"               // 9
    "lower = [0.0, 0.0, 0.0]\n"             // 10
    "upper = [0.01, 0.01, 0.01]\n";         // 11

// Water filling a 6 cm slice of the mill with one disc, in through the inlet.
inline const std::string valid_mill_fluid_scene =
    "[simulation]\n"                        // 1
    "end_time = 0.01\n"                     // 2
    "\n"                                    // 3
    "[materials.steel]\n"                   // 4
    "density = 7800.0\n"                    // 5
    "\n"                                    // 6
    "[mill]\n"                              // 7
    "material = \"steel\"\n"                // 8
    "chamber_height = 0.06\n"               // 9
    "disc_count = 1\n"                      // 10
    "speed_rpm = 300.0\n"                   // 11
    "ramp_time = 0.002\n"                   // 12
    "\n"                                    // 13
    "[fluid]\n"                             // 14
    "node_spacing = 0.01\n"                 // 15
    "\n"                                    // 16
    "[fluid.inflow]\n"                      // 17
    "rate = 6.667e-5\n";                    // 18

struct BadSceneCase {
  std::string name;
  std::string scene;                   // the scene text
  std::vector<std::string> overrides;  // --set arguments
  std::string key;                     // the key path the message must name ("" for syntax errors)
  std::string fragment;                // a part of the message that says what is expected
  int line;                            // the line it must name; 0: none; -1: not checked
  bool from_set = false;               // the message names "--set" instead of the file
};

// gtest prints a parameter on failure; the name says which case it is.
inline void PrintTo(const BadSceneCase& c, std::ostream* out) { *out << c.name; }

inline std::string edit(const std::string& old_text, const std::string& new_text, const std::string& base = valid_scene)
{
  std::string scene = base;
  const auto at = scene.find(old_text);
  if (at == std::string::npos) throw std::logic_error("test scene has no '" + old_text + "'");
  return scene.replace(at, old_text.size(), new_text);
}

inline std::vector<BadSceneCase> bad_scene_cases()
{
  const std::string region = "[particles.region]\nlower = [0.0, 0.0, 0.0]\nupper = [0.006, 0.006, 0.006]\n\n";
  const std::string domain = "\n[domain]\nlower = [0.0, 0.0, 0.0]\nupper = [0.01, 0.01, 0.01]\n";
  const std::string sizes = "[particles.sizes.beads]\ndiameter_min = 2e-3\ndiameter_max = 2e-3\n";
  return {
      {"UnknownKeyWithSuggestion", edit("time_step = 1e-6\n", "time_step = 1e-6\ntme_step = 2e-4\n"), {}, "simulation.tme_step",
       "unknown key; did you mean simulation.time_step?", 4},
      {"UnknownSectionWithSuggestion", valid_scene + "\n[outptu]\ninterval = 0.01\n", {}, "outptu", "did you mean output?", -1},
      {"UnknownKeyWithoutSuggestionListsTheKeys", edit("density = 3900.0\n", "density = 3900.0\ncolour = \"red\"\n"), {},
       "materials.bead.colour", "keys in [materials.bead] are: density, youngs_modulus", 7},
      {"NumberGivenAsString", edit("time_step = 1e-6", "time_step = \"fast\""), {}, "simulation.time_step",
       "expected a finite number > 0 (s)", 3},
      {"VectorWithTwoComponents", edit("end_time = 1e-4\n", "end_time = 1e-4\ngravity = [0.0, -9.81]\n"), {}, "simulation.gravity",
       "expected an array of 3 finite numbers (m/s²)", 3},
      {"NumberBeyondADouble", edit("end_time = 1e-4", "end_time = 1e400"), {}, "simulation.end_time", "out of the range of a double", 2},
      {"IntegerBeyond64Bits", edit("end_time = 1e-4\n", "end_time = 1e-4\nseed = 99999999999999999999\n"), {}, "simulation.seed",
       "out of the range of a 64-bit integer", 3},
      {"IntegerGivenAsFraction", edit("count = 8", "count = 8.5"), {}, "particles.count", "expected an integer in [1, 100000000]", 10},
      {"StringGivenAsNumber", edit("material = \"bead\"", "material = 5"), {}, "particles.material", "expected a string", 9},
      {"MissingRequiredKey", edit("end_time = 1e-4\n", ""), {}, "simulation.end_time", "expected a finite number > 0 (s)", 0},
      {"MissingRequiredSection", edit("[simulation]\nend_time = 1e-4\ntime_step = 1e-6\n", ""), {}, "simulation",
       "expected a table [simulation]", 0},
      {"MissingRequiredSubsection", edit(region, ""), {}, "particles.region", "expected a table [particles.region]", 0},
      {"MissingSizeDistribution", edit(sizes, ""), {}, "particles.sizes", "expected a table [particles.sizes]", 0},
      {"MissingDomain", edit(domain, ""), {}, "domain", "a scene with particles needs one", 0},
      {"NegativeDensity", edit("density = 3900.0", "density = -3900.0"), {}, "materials.bead.density",
       "expected a finite number > 0 (kg/m³)", 6},
      {"NegativeDiameter", edit("diameter_min = 2e-3", "diameter_min = -2e-3"), {}, "particles.sizes.beads.diameter_min",
       "expected a finite number > 0 (m)", 17},
      {"ZeroDiameter", edit("diameter_max = 2e-3", "diameter_max = 0.0"), {}, "particles.sizes.beads.diameter_max",
       "expected a finite number > 0 (m)", 18},
      {"LargestDiameterBelowSmallest", edit("diameter_max = 2e-3", "diameter_max = 1e-3"), {}, "particles.sizes.beads.diameter_max",
       "expected at least particles.sizes.beads.diameter_min", 18},
      {"GaussianKeyOnUniformSizes", edit("diameter_max = 2e-3\n", "diameter_max = 2e-3\nstd_diameter = 1e-4\n"), {},
       "particles.sizes.beads.std_diameter", "expected only for distribution = \"gaussian\"", 19},
      {"MassFractionsNotAddingUpToOne", edit("diameter_max = 2e-3\n", "diameter_max = 2e-3\nmass_fraction = 0.5\n"), {},
       "particles.sizes.beads.mass_fraction", "add up to 1", 19},
      {"NeitherCountNorMass", edit("count = 8\n", ""), {}, "particles.count", "exactly one of particles.count and particles.mass", 0},
      {"BothCountAndMass", edit("count = 8\n", "count = 8\nmass = 0.01\n"), {}, "particles.mass",
       "exactly one of particles.count and particles.mass", 11},
      {"CylinderKeyOnABoxRegion", edit("upper = [0.006, 0.006, 0.006]\n", "upper = [0.006, 0.006, 0.006]\nheight = 0.01\n"), {},
       "particles.region.height", "expected only for shape = \"cylinder\"", 15},
      {"PoissonRatioOfOneHalf", edit("density = 3900.0\n", "density = 3900.0\npoisson_ratio = 0.5\n"), {},
       "materials.bead.poisson_ratio", "expected a finite number in [0, 0.5)", 7},
      {"NegativePoissonRatio", edit("density = 3900.0\n", "density = 3900.0\npoisson_ratio = -0.1\n"), {},
       "materials.bead.poisson_ratio", "expected a finite number in [0, 0.5)", 7},
      {"NegativeFriction", edit("density = 3900.0\n", "density = 3900.0\nsliding_friction = -0.2\n"), {},
       "materials.bead.sliding_friction", "expected a finite number >= 0", 7},
      {"DampingAtCritical", edit("density = 3900.0\n", "density = 3900.0\ndamping_ratio = 1.0\n"), {},
       "materials.bead.damping_ratio", "expected a finite number in [0, 1)", 7},
      {"ZeroTimeStep", edit("time_step = 1e-6", "time_step = 0.0"), {}, "simulation.time_step", "expected a finite number > 0 (s)", 3},
      {"NotANumberTimeStep", edit("time_step = 1e-6", "time_step = nan"), {}, "simulation.time_step", "expected a finite number > 0", 3},
      {"TimeStepAboveTheStabilityLimit", edit("time_step = 1e-6", "time_step = 1e-4"), {}, "simulation.time_step",
       "the stability limit of the stiffest contact; set simulation.force_time_step = true", 3},
      {"TimeStepFactorAboveTheStabilityLimit", edit("time_step = 1e-6", "time_step_factor = 1.0"), {}, "simulation.time_step_factor",
       "the stability limit of the stiffest contact", 3},
      {"TimeStepAndTimeStepFactor", edit("time_step = 1e-6\n", "time_step = 1e-6\ntime_step_factor = 0.2\n"), {},
       "simulation.time_step_factor", "either simulation.time_step or simulation.time_step_factor", 4},
      {"TimeStepLongerThanTheRun", edit("time_step = 1e-6", "time_step = 0.1\nforce_time_step = true"), {}, "simulation.time_step",
       "expected a time step of at most simulation.end_time", 3},
      {"OutputIntervalBelowTimeStep", valid_scene + "\n[output]\ninterval = 1e-7\n", {}, "output.interval", "expected at least the time step", 25},
      {"UnknownMaterial", edit("material = \"bead\"", "material = \"steel\""), {}, "particles.material",
       "expected the name of a [materials.NAME] table: bead", 9},
      {"TableNameWithADot", valid_scene + "\n[materials.\"a.b\"]\ndensity = 2500.0\n", {}, "materials.a.b",
       "expected a NAME of letters, digits, '_' and '-'", -1},
      {"ArrayOfTablesForNamedTables", edit("[materials.bead]\ndensity = 3900.0\n", "[[materials]]\ndensity = 3900.0\n"), {}, "materials",
       "expected a table [materials.NAME]", 5},
      {"MaterialThatIsNotATable", edit("[materials.bead]\ndensity = 3900.0\n", "[materials]\nbead = 5\n"), {}, "materials.bead",
       "expected a table [materials.NAME]", 6},
      {"UnknownWallMaterial", valid_scene + "\n[plane_walls.floor]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"glass\"\n", {},
       "plane_walls.floor.material", "expected the name of a [materials.NAME] table: bead", 27},
      {"ZeroWallNormal", valid_scene + "\n[plane_walls.floor]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]\nmaterial = \"bead\"\n", {},
       "plane_walls.floor.normal", "expected a non-zero vector", 26},
      {"PairOfUnknownMaterials", valid_scene + "\n[pairs.x]\nmaterials = [\"bead\", \"steel\"]\n", {}, "pairs.x.materials",
       "expected the name of a [materials.NAME] table", 25},
      {"MoreParticlesThanFit", edit("count = 8", "count = 15"), {}, "particles.count", "expected at most 14 spheres", 10},
      {"InvertedDomain", edit("upper = [0.01, 0.01, 0.01]", "upper = [0.01, -0.01, 0.01]"), {}, "domain.upper",
       "expected every component above domain.lower", 22},
      {"RegionOutsideDomain", edit("upper = [0.01, 0.01, 0.01]", "upper = [0.005, 0.01, 0.01]"), {}, "particles.region.upper",
       "expected the region inside the domain", 14},
      {"FluidWithParticles", valid_scene + "\n[fluid]\nnode_spacing = 0.002\nlower = [0.0, 0.0, 0.0]\nupper = [0.004, 0.004, 0.004]\n", {},
       "particles", "the coupling of beads and fluid is not built yet", 0},
      {"FluidWithoutDomain", edit("[domain]\nlower = [0.0, 0.0, 0.0]\nupper = [0.01, 0.01, 0.02]\n", "", valid_fluid_scene), {}, "domain",
       "its faces are the fluid's walls", 0},
      {"FluidOutsideTheDomain", edit("upper = [0.01, 0.01, 0.01]", "upper = [0.01, 0.01, 0.03]", valid_fluid_scene), {}, "fluid.upper",
       "expected the fluid box inside the domain", 11},
      {"FluidBoxThinnerThanTheSpacing", edit("upper = [0.01, 0.01, 0.01]", "upper = [0.01, 0.001, 0.01]", valid_fluid_scene), {}, "fluid.upper",
       "at least fluid.node_spacing", 11},
      {"CrossFluidWithoutItsParameters", edit("node_spacing = 0.0025\n", "node_spacing = 0.0025\nmodel = \"cross\"\n", valid_fluid_scene), {},
       "fluid.viscosity_infinity", "a value for model = \"cross\"", 0},
      {"CrossParameterOnANewtonianFluid", edit("node_spacing = 0.0025\n", "node_spacing = 0.0025\nrate_index = 1.3\n", valid_fluid_scene), {},
       "fluid.rate_index", "expected only for model = \"cross\"", 10},
      // h/U = 0.0025 m / √(2·9.81·0.01) m/s = 5.6 ms.
      {"FluidTimeStepAboveTheLimit", edit("end_time = 0.01\n", "end_time = 0.01\ntime_step = 0.008\n", valid_fluid_scene), {}, "simulation.time_step",
       "fluid.node_spacing over the fluid's speed scale", 3},
      {"InflowIntoALagrangianFluid", valid_fluid_scene + "\n[fluid.inflow]\nface = \"x_min\"\nrate = 1e-6\n", {}, "fluid.inflow.face",
       "expected fluid.eulerian = true", 14},
      {"OutflowThroughAFaceTheFluidDoesNotTouch",
       edit("upper = [0.01, 0.01, 0.01]", "upper = [0.01, 0.01, 0.01]\neulerian = true", valid_fluid_scene) + "\n[fluid.outflow]\nface = \"z_max\"\n", {},
       "fluid.outflow.face", "expected a face the fluid box touches", 15},
      {"FluidBoxWithoutItsCorners", edit("lower = [0.0, 0.0, 0.0]\nupper = [0.01, 0.01, 0.01]\n", "", valid_fluid_scene), {},
       "fluid.lower", "the corners of the fluid box (m) without [mill]", 0},
      {"FluidBoxInTheMill", edit("node_spacing = 0.01\n", "node_spacing = 0.01\nupper = [0.01, 0.01, 0.01]\n", valid_mill_fluid_scene), {},
       "fluid.upper", "expected no fluid.upper with [mill]: the fluid fills the chamber", 16},
      {"InflowFaceInTheMill", edit("rate = 6.667e-5\n", "rate = 6.667e-5\nface = \"z_min\"\n", valid_mill_fluid_scene), {},
       "fluid.inflow.face", "in through the inlet patch", 19},
      {"OutflowFaceInTheMill", valid_mill_fluid_scene + "\n[fluid.outflow]\nface = \"z_max\"\n", {}, "fluid.outflow",
       "the mill's outlet patch in the lid is always open", 0},
      {"MillFluidSpacingWiderThanTheGap", edit("node_spacing = 0.01\n", "node_spacing = 0.02\n", valid_mill_fluid_scene), {},
       "fluid.node_spacing", "expected less than the gap between the discs and the casing", 15},
      {"MillFluidTimeStepAboveTheLimit", edit("end_time = 0.01\n", "end_time = 0.01\ntime_step = 0.008\n", valid_mill_fluid_scene), {},
       "simulation.time_step", "the discs' rim speed", 3},
      // The patch circles sit halfway between the default shaft (0.04 m across)
      // and casing (0.15 m): (0.15 − 0.04)/2 = 0.055 m across at most.
      {"MillPatchWiderThanTheAnnulus", edit("ramp_time = 0.002\n", "ramp_time = 0.002\ninlet_diameter = 0.06\n", valid_mill_fluid_scene), {},
       "mill.inlet_diameter", "must fit between them", 13},
      {"MillPatchNarrowerThanTwoNodeSpacings", edit("ramp_time = 0.002\n", "ramp_time = 0.002\noutlet_diameter = 0.015\n", valid_mill_fluid_scene),
       {}, "mill.outlet_diameter", "expected at least 2·fluid.node_spacing = 0.02 m", 13},
      // 1 µm elements: some 1e12 triangles.
      {"MillElementSizeInTheWrongUnit", edit("ramp_time = 0.002\n", "ramp_time = 0.002\nelement_size = 1e-6\n", valid_mill_fluid_scene), {},
       "mill.element_size", "expected at most 1e7 triangles", 13},
      {"FluidWithAWallMaterial", edit("upper = [0.01, 0.01, 0.02]\n", "upper = [0.01, 0.01, 0.02]\nwall_material = \"steel\"\n", valid_fluid_scene) +
                                     "\n[materials.steel]\ndensity = 7800.0\n", {},
       "domain.wall_material", "expected no domain.wall_material with [fluid]", 7},
      {"FluidWithPlaneWalls", valid_fluid_scene +
                                  "\n[materials.glass]\ndensity = 2500.0\n\n[plane_walls.floor]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n"
                                  "material = \"glass\"\n", {},
       "plane_walls", "plane_walls = {table}: expected no [plane_walls.NAME] with [fluid]", 0},
      {"TomlSyntaxError", edit("count = 8", "count = = 8"), {}, "", "expected valid TOML", 10},
      {"SetOutOfRange", valid_scene, {"simulation.time_step=0"}, "simulation.time_step", "expected a finite number > 0 (s)", 0, true},
      {"SetUnknownKey", valid_scene, {"simulation.timestep=1e-4"}, "simulation.timestep", "did you mean simulation.time_step?", 0, true},
      {"SetWithoutValue", valid_scene, {"simulation.time_step"}, "simulation.time_step", "expected KEY.PATH=VALUE", 0, true},
      {"SetWithoutKey", valid_scene, {"=3"}, "", "expected KEY.PATH=VALUE with a dotted key path, e.g. simulation.time_step=1e-5, not '=3'", 0, true},
      {"SetBelowAValue", valid_scene, {"simulation.time_step.x=1"}, "simulation.time_step", "is a value, not a table", 0, true},
      // A table that only --set brings in is --set's, not the file's line 1.
      {"SetUnknownSection", valid_scene, {"simulaton.time_step=1e-4"}, "simulaton", "unknown key", 0, true},
      {"SetUnknownSubsection", valid_scene, {"simulation.sub.x=1"}, "simulation.sub", "unknown key", 0, true},
  };
}

}  // namespace millsim::testing
