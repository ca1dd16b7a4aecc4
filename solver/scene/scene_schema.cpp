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
  return {std::move(path), ValueKind::Real, std::move(unit), false, true, fallback, bounds, {}, std::move(description)};
}
KeySpec optional_real(std::string path, std::string unit, Bounds bounds, std::string description)
{
  return {std::move(path), ValueKind::Real, std::move(unit), false, false, 0.0, bounds, {}, std::move(description)};
}
KeySpec required_real(std::string path, std::string unit, Bounds bounds, std::string description)
{
  return {std::move(path), ValueKind::Real, std::move(unit), true, false, 0.0, bounds, {}, std::move(description)};
}
KeySpec integer(std::string path, std::string unit, std::int64_t fallback, Bounds bounds, std::string description)
{
  return {std::move(path), ValueKind::Integer, std::move(unit), false, true, fallback, bounds, {}, std::move(description)};
}
KeySpec optional_integer(std::string path, std::string unit, Bounds bounds, std::string description)
{
  return {std::move(path), ValueKind::Integer, std::move(unit), false, false, std::int64_t{0}, bounds, {}, std::move(description)};
}
KeySpec vector3(std::string path, std::string unit, Vector3 fallback, std::string description)
{
  return {std::move(path), ValueKind::Vector3, std::move(unit), false, true, fallback, {}, {}, std::move(description)};
}
KeySpec required_vector3(std::string path, std::string unit, std::string description)
{
  return {std::move(path), ValueKind::Vector3, std::move(unit), true, false, Vector3{0, 0, 0}, {}, {}, std::move(description)};
}
KeySpec optional_vector3(std::string path, std::string unit, std::string description)
{
  return {std::move(path), ValueKind::Vector3, std::move(unit), false, false, Vector3{0, 0, 0}, {}, {}, std::move(description)};
}
KeySpec required_string(std::string path, std::string description)
{
  return {std::move(path), ValueKind::String, "-", true, false, std::string(), {}, {}, std::move(description)};
}
KeySpec optional_string(std::string path, std::string description)
{
  return {std::move(path), ValueKind::String, "-", false, false, std::string(), {}, {}, std::move(description)};
}
KeySpec boolean(std::string path, bool fallback, std::string description)
{
  return {std::move(path), ValueKind::Boolean, "-", false, true, fallback, {}, {}, std::move(description)};
}
KeySpec choice(std::string path, std::vector<std::string> choices, std::string description)
{
  const std::string first = choices.front();
  return {std::move(path), ValueKind::Choice, "-", false, true, first, {}, std::move(choices), std::move(description)};
}
KeySpec required_choice(std::string path, std::vector<std::string> choices, std::string description)
{
  return {std::move(path), ValueKind::Choice, "-", true, false, std::string(), {}, std::move(choices), std::move(description)};
}
KeySpec optional_choice(std::string path, std::vector<std::string> choices, std::string description)
{
  return {std::move(path), ValueKind::Choice, "-", false, false, std::string(), {}, std::move(choices), std::move(description)};
}
KeySpec required_name_pair(std::string path, std::string description)
{
  return {std::move(path), ValueKind::NamePair, "-", true, false, NamePair{}, {}, {}, std::move(description)};
}

}  // namespace

const std::vector<SectionSpec>& scene_sections()
{
  static const std::vector<SectionSpec> sections = {
      {"simulation", Presence::Required, false, "Time integration: how long, how fine, body forces and failure limits."},
      {"output", Presence::Always, false, "What the run writes into its directory, and how often."},
      {"domain", Presence::Optional, false,
       "An axis-aligned box that bounds the scene (required when the scene has particles). The contact search "
       "grid covers it, and a particle that leaves it stops the run (exit 3). Written to the results as the "
       "triangle mesh `domain` (12 triangles, normals inwards)."},
      {"contact", Presence::Always, false,
       "The linear spring–dashpot contact law (paper Sec. 3.1) and the contact search. The normal stiffness "
       "of a contact is the series spring k_n = s_i·s_j/(s_i + s_j) of the two sides' stiffness factors "
       "s = stiffness_scale·K·r, with K = E/(3(1 − 2ν)) the bulk modulus and r the particle radius (a wall "
       "side uses the particle's radius); `normal_stiffness` instead gives every contact the same k_n. The "
       "contact ends when the overlap returns to zero; the normal force is not clipped."},
      {"spectrum", Presence::Always, false,
       "Collision energy spectrum (paper Sec. 4.4): the normal energy ½·m*·v_n² of every bead–bead collision "
       "at impact, counted in log-spaced bins from `lowest_energy` up (Beinert et al. 2015)."},
      {"materials", Presence::Optional, true,
       "Named materials, one table each: `[materials.NAME]`. Particles and walls refer to a material by NAME."},
      {"materials.*", Presence::Optional, false, "One material."},
      {"pairs", Presence::Optional, true,
       "Friction and damping for a pair of materials, overriding the default (the mean of the two materials' "
       "values): `[pairs.NAME]` with `materials = [\"bead\", \"steel\"]`."},
      {"pairs.*", Presence::Optional, false, "One material pair; keys left out keep the default."},
      {"plane_walls", Presence::Optional, true, "Infinite planes the particles cannot cross: `[plane_walls.NAME]`."},
      {"plane_walls.*", Presence::Optional, false, "One plane wall."},
      {"cylinder_walls", Presence::Optional, true,
       "Infinite circular cylinders: `[cylinder_walls.NAME]`, the media inside (a casing) or outside (a shaft)."},
      {"cylinder_walls.*", Presence::Optional, false, "One cylinder wall."},
      {"mill", Presence::Optional, false,
       "The simplified HIG5 pilot mill (paper Sec. 3.4; dimensions marked assumed in PARAMETERS.md) as rigid "
       "triangle meshes: the casing (wall, floor and lid; static) and the shaft with `disc_count` discs (the "
       "bottom disc and the agitator discs), which turn about the vertical axis through `base_center` at "
       "`speed_rpm`, reached by a linear ramp over `ramp_time` that begins at `start_time`. Parts in the "
       "results: `casing`, `shaft`, `disc_1` (bottom) .. `disc_N`."},
      {"mesh_walls", Presence::Optional, true,
       "Rigid parts from STL files (ASCII or binary): `[mesh_walls.NAME]`, each one part with its own "
       "material and motion (static, or turning about an axis like the mill's agitator)."},
      {"mesh_walls.*", Presence::Optional, false, "One STL part."},
      {"power", Presence::Always, false,
       "Torque and power of the turning parts: T about each part's axis from every contact on it, each step; "
       "P = T_drive·ω with T_drive the torque the drive applies (positive when the drive does work on the mill "
       "contents). Time series in timeseries.csv; mean and standard deviation over the steady window "
       "[window_start, end_time] in summary.json."},
      {"wear", Presence::Always, false,
       "Archard wear (paper Sec. 4.3) of every mesh triangle: depth rate (k/H)·p·|v_slide|, with p = F_n/A "
       "of each contact on it. Per-triangle depth in the results as the cell field `wear_depth`, totals per "
       "part in summary.json."},
      {"particles", Presence::Optional, false,
       "Spheres inserted at t = 0 without overlap: sites of a face-centred cubic lattice whose spacing is the "
       "largest diameter (plus 0.1% clearance), filling `region`, are taken in an order shuffled with "
       "simulation.seed, and each gets a diameter drawn from `sizes`. Give either `count` or `mass`."},
      {"particles.region", Presence::Optional, false,
       "Where the particles are inserted: a box, or a cylinder or annulus about a vertical (z) axis. Required "
       "unless particles.restart_from gives the particles."},
      {"particles.sizes", Presence::Required, true,
       "The size distribution as one or more components, `[particles.sizes.NAME]`, mixed by mass fraction."},
      {"particles.sizes.*", Presence::Optional, false,
       "One component: diameters uniform or Gaussian (truncated to [diameter_min, diameter_max]); "
       "diameter_min = diameter_max gives equal spheres."},
      {"fluid", Presence::Optional, false,
       "The grinding fluid as PFEM nodes (paper Sec. 3.2). Without [mill]: a box of fluid at t = 0 (`lower`, `upper`), "
       "filled with nodes on a cubic lattice of spacing `node_spacing`, inside the [domain] box (required), whose six "
       "faces are the fluid's walls (`wall_condition`). With [mill]: the fluid fills the mill's chamber and runs full, on "
       "fixed nodes on rings about the axis `node_spacing` apart (docs/mill-fluid.md); the shaft and discs drag it "
       "(no slip at their speed), the casing holds it (no slip), the inlet patch in the floor takes `[fluid.inflow]`'s "
       "rate and the outlet patch in the lid is open (p = 0); the fluid's torque on the agitator adds to the drive power. "
       "Water (the default: paper Table 1) or the slurry's Cross law (paper Eq. 13, `model = \"cross\"`). Without "
       "particles the fluid's step is the run's time step: simulation.time_step, or derived from `courant` (see "
       "docs/pfem.md). Not yet with particles, STL parts or plane and cylinder walls."},
      {"fluid.inflow", Presence::Optional, false,
       "Fluid entering at `rate`. Without [mill]: through a face of the domain, where the fluid box touches it; its nodes "
       "are held at the plug velocity whose P1 flux is the rate (nodes also on a no-slip face at rest); needs "
       "fluid.eulerian = true. With [mill]: through the mill's inlet patch (mill.inlet_diameter), no `face`."},
      {"fluid.outflow", Presence::Optional, false,
       "A face of the domain, where the fluid box touches it, open to the outside: p = 0 and the do-nothing condition "
       "(zero viscous traction). Needs fluid.eulerian = true. Not with [mill], whose outlet patch is always open."},
  };
  return sections;
}

const std::vector<KeySpec>& scene_keys()
{
  static const std::vector<KeySpec> keys = {
      required_real("simulation.end_time", "s", positive(), "Simulated time at which the run stops."),
      optional_real("simulation.time_step", "s", positive(),
                    "Time step of the explicit integrator (velocity Verlet). Give this or time_step_factor. A step above "
                    "the stability limit of the stiffest contact is refused unless force_time_step = true."),
      optional_real("simulation.time_step_factor", "-", positive(),
                    "c_t of the paper: time step = c_t·min over particles of √(m/k), k = s/2 the particle's stiffness "
                    "against an identical partner (paper Sec. 3.1). Give this or time_step."),
      boolean("simulation.force_time_step", false,
              "Run with a time_step above the single-contact stability limit anyway (for studies of where the "
              "integration fails; the run-time detectors still stop a diverging run)."),
      vector3("simulation.gravity", "m/s²", {0, 0, -9.81}, "Gravitational acceleration."),
      integer("simulation.seed", "-", 1, closed(0, 2147483647),
              "Seed of every random choice, so a run at a fixed thread count is reproducible."),
      integer("simulation.check_interval", "steps", 100, closed(1, 1e9),
              "Steps between scans of the state for numerical failure (NaN or infinite values, runaway speed); a "
              "failure stops the run with exit 3. The state is also scanned before every output."),
      real("simulation.max_speed", "m/s", 100.0, positive(),
           "A particle faster than this is taken as a diverging integration (runaway kinetic energy) and stops the "
           "run with exit 3. A particle or fluid node that starts faster (at t = 0) is refused as input (exit 2)."),
      real("output.interval", "s", 0.01, positive(),
           "Simulated time between outputs (a frame in results.h5/xdmf and a row in timeseries.csv). The "
           "first output is at t = 0, the last at the end of the run. Must be at least the time step; rounded to the "
           "nearest whole number of time steps."),
      real("output.progress_interval", "s", 5.0, positive(),
           "Wall-clock seconds between progress lines when stderr is not a terminal (a terminal gets a "
           "line redrawn several times a second)."),
      required_vector3("domain.lower", "m", "Lower corner of the box."),
      required_vector3("domain.upper", "m", "Upper corner of the box; every component above the lower corner's."),
      optional_string("domain.wall_material", "When given, the six faces of the box are plane walls of this material."),
      real("contact.stiffness_scale", "-", 1.0, positive(),
           "κ in s = κ·K·r (*assumed* 1; LS-DYNA, the paper's code, calls it NormK)."),
      optional_real("contact.normal_stiffness", "N/m", positive(),
                    "When given, every contact (particle or wall) has this normal stiffness and E, ν and κ are not used for it."),
      real("contact.tangential_stiffness_ratio", "-", 2.0 / 7.0, positive(),
           "k_t / k_n. 2/7 makes the tangential and normal oscillation periods of a sphere equal (also the default "
           "of LAMMPS)."),
      real("contact.tangential_damping_ratio", "-", 0.0, closed(0, 1),
           "Tangential dashpot as a fraction of 2√(k_t·m*) (*assumed* 0: the paper names no tangential damping)."),
      real("contact.skin_ratio", "-", 0.3, {0, 10, false, true},
           "Neighbour-list skin as a fraction of the largest particle radius. The list is rebuilt when a particle "
           "has moved half the skin. Larger: fewer rebuilds, more pairs to check."),
      real("contact.max_overlap_ratio", "-", 0.1, {0, 1, false, true},
           "An overlap above this fraction of the smaller radius is taken as a failure (too soft a contact, too "
           "large a time step, too fast an impact) and stops the run with exit 3."),
      real("spectrum.lowest_energy", "J", 1e-15, positive(), "Lower edge of the first bin (paper: 1e-15 J)."),
      real("spectrum.bins_per_decade", "-", 10.0, {0, 1000, false, true}, "Bins per factor of ten in energy."),
      integer("spectrum.decades", "-", 16, closed(1, 100), "Decades covered; the last bin also collects everything above."),
      required_real("materials.*.density", "kg/m³", positive(), "Solid density (paper Table 3: 3900 for the beads)."),
      real("materials.*.youngs_modulus", "Pa", 3e8, positive(),
           "Young's modulus E (paper: 300 MPa, reduced 1000× from the real ceramic to enlarge the time step)."),
      real("materials.*.poisson_ratio", "-", 0.21, {0, 0.5, true, false}, "Poisson's ratio ν (paper Table 3: 0.21)."),
      real("materials.*.sliding_friction", "-", 0.11, non_negative(), "Coulomb sliding friction μ_s against the same material (paper: 0.11 bead–bead)."),
      real("materials.*.rolling_friction", "-", 0.01, non_negative(),
           "Rolling friction μ_r against the same material (paper: 0.01): a torque μ_r·R*·F_n against the rolling."),
      real("materials.*.damping_ratio", "-", 0.5, {0, 1, true, false},
           "Normal damping as a fraction of critical damping 2√(k_n·m*) (paper: 0.5, read as a fraction of critical)."),
      required_name_pair("pairs.*.materials", "The two materials, e.g. [\"bead\", \"steel\"]."),
      optional_real("pairs.*.sliding_friction", "-", non_negative(), "μ_s of the pair (paper: 0.5 bead–steel)."),
      optional_real("pairs.*.rolling_friction", "-", non_negative(), "μ_r of the pair (paper: 0.01 bead–steel)."),
      optional_real("pairs.*.damping_ratio", "-", {0, 1, true, false}, "ζ_n of the pair."),
      required_vector3("plane_walls.*.point", "m", "A point of the plane."),
      required_vector3("plane_walls.*.normal", "-", "Normal pointing to the side the particles are on (non-zero; need not be unit length)."),
      required_string("plane_walls.*.material", "Name of a table in [materials]."),
      required_vector3("cylinder_walls.*.point", "m", "A point of the axis."),
      vector3("cylinder_walls.*.axis", "-", {0, 0, 1}, "Direction of the axis (non-zero; need not be unit length)."),
      required_real("cylinder_walls.*.radius", "m", positive(), "Radius of the cylinder surface."),
      boolean("cylinder_walls.*.media_inside", true, "true: the particles are inside (a casing); false: outside (a shaft)."),
      required_string("cylinder_walls.*.material", "Name of a table in [materials]."),
      required_string("mill.material", "Name of a table in [materials] (the paper's steel: DE–FE friction 0.5, rolling 0.01)."),
      vector3("mill.base_center", "m", {0, 0, 0}, "Centre of the floor; the axis is vertical (+z) through it."),
      real("mill.chamber_diameter", "m", 0.150, positive(), "Inner diameter of the casing (assumed)."),
      real("mill.chamber_height", "m", 0.3508, positive(), "Floor to lid; the default encloses 6.2 L with the default diameter."),
      real("mill.shaft_diameter", "m", 0.040, positive(), "Shaft diameter (assumed)."),
      real("mill.disc_diameter", "m", 0.120, positive(), "Diameter of every disc (assumed)."),
      real("mill.disc_thickness", "m", 0.010, positive(), "Thickness of every disc (assumed)."),
      integer("mill.disc_count", "-", 9, closed(1, 30), "Discs on the shaft, the bottom one included (paper: 9). With [mesh_walls] at most 32 parts in all: "
              "casing, shaft, the discs and each STL part."),
      real("mill.disc_spacing", "m", 0.039, positive(), "From one disc's bottom face to the next one's (assumed)."),
      real("mill.bottom_clearance", "m", 0.020, positive(), "From the floor to the bottom disc's bottom face (assumed)."),
      real("mill.element_size", "m", 0.01, positive(),
           "Largest triangle edge along the surfaces (about); the circumference gets 2π·R/element_size segments. At "
           "most 1e7 triangles in all (the full HIG5 at 1 cm has 18 528)."),
      real("mill.inlet_diameter", "m", 0.02, positive(),
           "Circular inlet in the floor, halfway between shaft and casing (assumed); its triangles are marked "
           "patch 1 in the casing's `patch` cell field (for the fluid). At most (chamber_diameter − shaft_diameter)/2; with a "
           "fluid and an inflow at least 2·fluid.node_spacing, so that the patch holds fluid nodes."),
      real("mill.outlet_diameter", "m", 0.02, positive(), "Circular outlet in the lid, opposite the inlet (assumed); patch 2. At most "
           "(chamber_diameter − shaft_diameter)/2; with a fluid at least 2·fluid.node_spacing."),
      real("mill.speed_rpm", "rpm", 0.0, non_negative(), "Final speed of the shaft and discs (paper: 300, 450, 600 rpm water; 550 rpm slurry)."),
      real("mill.ramp_time", "s", 0.5, non_negative(), "Duration of the linear ramp from rest to speed_rpm (paper: 0.5 s)."),
      real("mill.start_time", "s", 0.0, non_negative(), "Time at which the ramp begins (e.g. after the media have settled)."),
      required_string("mesh_walls.*.file", "STL file, relative to the scene file's folder or absolute."),
      real("mesh_walls.*.scale", "-", 1.0, positive(), "Factor from the file's units to m (0.001 for a file in millimetres)."),
      required_string("mesh_walls.*.material", "Name of a table in [materials]."),
      vector3("mesh_walls.*.axis_point", "m", {0, 0, 0}, "A point of the rotation axis."),
      vector3("mesh_walls.*.axis", "-", {0, 0, 1}, "Direction of the rotation axis (right-handed, non-zero; need not be unit length)."),
      real("mesh_walls.*.speed_rpm", "rpm", 0.0, non_negative(), "Final speed of the part (paper: 300, 450, 600 rpm water; 550 rpm slurry)."),
      real("mesh_walls.*.ramp_time", "s", 0.5, non_negative(), "Duration of the linear ramp from rest to speed_rpm (paper: 0.5 s)."),
      real("mesh_walls.*.start_time", "s", 0.0, non_negative(), "Time at which the ramp begins (e.g. after the media have settled)."),
      optional_real("power.window_start", "s", non_negative(),
                    "Start of the steady window for the power statistics (default: the end of the latest ramp)."),
      real("wear.coefficient", "1/Pa", 0.0, non_negative(),
           "k/H, Archard's wear coefficient over the hardness of the mill material (not in the paper: assumed per "
           "scene; 0 turns wear off)."),
      required_string("particles.material", "Name of a table in [materials]."),
      optional_string("particles.restart_from",
                      "An earlier run directory (relative to the scene file's folder, or absolute): the particles start from its "
                      "last complete frame (position, velocity, spin, diameter, material by name) instead of being inserted, "
                      "e.g. a bed settled once and stirred at several speeds. count, mass and region are then not used (a region "
                      "given is still checked, so the scene stays valid without restart_from), "
                      "sizes must cover the saved diameters, initial_size_ratio must be 1. The run's time starts at 0 with "
                      "every part at its angle 0, and the contacts' tangential springs start from zero."),
      optional_integer("particles.count", "-", closed(1, 1e8), "Number of spheres. Give this or mass."),
      optional_real("particles.mass", "kg", positive(), "Total mass of the spheres (paper: 8.93 kg water case). Give this or count."),
      vector3("particles.initial_velocity", "m/s", {0, 0, 0}, "Velocity every sphere starts with."),
      real("particles.initial_size_ratio", "-", 1.0, {0.5, 1, true, true},
           "Diameters at insertion as a fraction of the drawn ones, growing linearly to full size over "
           "growth_time: inserts a charge denser than the insertion lattice allows (the paper's 8.93 kg in the "
           "HIG5 needs 0.92). Masses, inertias and stiffnesses follow the diameter."),
      real("particles.growth_time", "s", 0.0, non_negative(), "Duration of the growth to full size (needed when initial_size_ratio < 1)."),
      real("particles.velocity_spread", "m/s", 0.0, non_negative(),
           "Random velocity added to each sphere: every component uniform in [−spread, spread] (seeded), e.g. to start "
           "an agitated bed."),
      choice("particles.region.shape", {"box", "cylinder"}, "box: lower and upper; cylinder: base_center, height, outer_radius, inner_radius."),
      optional_vector3("particles.region.lower", "m", "Box: lower corner."),
      optional_vector3("particles.region.upper", "m", "Box: upper corner."),
      optional_vector3("particles.region.base_center", "m", "Cylinder: centre of the bottom face; the axis is vertical (z)."),
      optional_real("particles.region.height", "m", positive(), "Cylinder: height."),
      optional_real("particles.region.outer_radius", "m", positive(), "Cylinder: outer radius."),
      optional_real("particles.region.inner_radius", "m", non_negative(), "Cylinder: inner radius, e.g. the shaft's (default 0: a full cylinder)."),
      choice("particles.sizes.*.distribution", {"uniform", "gaussian"}, "Diameters uniform in [min, max], or Gaussian truncated to it."),
      required_real("particles.sizes.*.diameter_min", "m", positive(), "Smallest diameter."),
      required_real("particles.sizes.*.diameter_max", "m", positive(), "Largest diameter (at least diameter_min)."),
      optional_real("particles.sizes.*.mean_diameter", "m", positive(), "Gaussian only: mean before truncation (default: midpoint of min and max)."),
      optional_real("particles.sizes.*.std_diameter", "m", positive(),
                    "Gaussian only: standard deviation before truncation (default: (max − min)/6, *assumed*)."),
      real("particles.sizes.*.mass_fraction", "-", 1.0, {0, 1, false, true}, "Share of the total mass in this component; the shares must add up to 1."),
      choice("fluid.model", {"newtonian", "cross"},
             "newtonian: μ = viscosity; cross: μ(γ̇) = μ∞ + (μ0 − μ∞)/(1 + (λ·γ̇)^n) with μ0 = viscosity (paper Eq. 13)."),
      real("fluid.density", "kg/m³", 1000.0, positive(), "ρ (paper Table 1: water 1000, slurry 1480)."),
      real("fluid.viscosity", "Pa·s", 1.052e-3, positive(),
           "Newtonian viscosity, or the Cross law's zero-shear μ0 (paper Table 1: water 1.052e-3, slurry 1.498)."),
      optional_real("fluid.viscosity_infinity", "Pa·s", positive(), "Cross only: μ∞ (paper Table 1, slurry: 0.006)."),
      optional_real("fluid.time_constant", "s", positive(), "Cross only: λ (paper Table 1, slurry: 0.579)."),
      optional_real("fluid.rate_index", "-", positive(), "Cross only: n (paper Table 1, slurry: 1.331)."),
      required_real("fluid.node_spacing", "m", positive(),
                    "Spacing h of the node lattice; also the length scale of the alpha shape, of remeshing and of the time step."),
      optional_vector3("fluid.lower", "m", "Lower corner of the fluid at t = 0 (inside the domain); required without [mill], not with it."),
      optional_vector3("fluid.upper", "m",
                       "Upper corner of the fluid at t = 0; each side at least one node_spacing long; required without [mill], not with it."),
      vector3("fluid.initial_velocity", "m/s", {0, 0, 0}, "Velocity every node starts with. Not with [mill]."),
      choice("fluid.wall_condition", {"no_slip", "slip"},
             "At the faces of [domain]: no_slip (the fluid sticks) or slip (free slip: no flow through the face, no "
             "friction along it, e.g. a symmetry plane). A node that reaches a face takes its condition. Not with [mill] "
             "(no slip on every wall)."),
      real("fluid.courant", "-", 0.2, {0, 1, false, true},
           "Without particles and without simulation.time_step: time step = courant·node_spacing/U, with U the larger "
           "of |initial_velocity| and the free-fall speed √(2·|g|·H) over the fluid's height H; in a mill, the larger of "
           "the discs' rim speed at mill.speed_rpm and the inlet's plug speed."),
      real("fluid.alpha", "-", 1.3, {1, 3, true, true},
           "Alpha-shape factor: a tetrahedron is fluid when its circumradius is below alpha·h (geometry/alpha_mesh)."),
      real("fluid.smoothing", "-", 0.3, {0, 1, true, true},
           "Laplacian smoothing between remeshes (the paper's ALE mesh motion): after each step every interior node "
           "moves this fraction of the way to the mean of its neighbours, its velocity and pressure interpolated there "
           "(0: purely Lagrangian). Not with [mill] (fixed nodes)."),
      real("fluid.free_surface_distance", "-", 0.5, {0, 2, true, true},
           "How p = 0 holds on the free surface. 0: held at the free-surface nodes, which then have no continuity "
           "equation (the surface layer loses volume). Above 0: weakly, with every node's continuity equation kept: "
           "the step's pressure increment falls linearly to zero this many face sizes beyond the surface nodes "
           "(see docs/pfem.md). Not with [mill] (a full chamber)."),
      boolean("fluid.volume_correction", false,
              "Hold the fluid's volume at its initial value by a global correction of the free surface's normal velocity "
              "(one value for the whole surface each step, relaxing the drift over 10 steps; see docs/pfem.md). The volume "
              "it adds is reported (summary.json fluid.volume_correction_m3). Not with [mill] (a full chamber)."),
      boolean("fluid.eulerian", false,
              "Fix every node in place (Eulerian, with the convective term) instead of moving them with the fluid "
              "(Lagrangian): for a box that runs full, with inflow and outflow. Not with [mill], whose fluid is always on "
              "fixed nodes."),
      optional_choice("fluid.inflow.face", {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"},
                      "The domain face the fluid enters through; required without [mill], not with it (the mill's inlet patch)."),
      required_real("fluid.inflow.rate", "m³/s", positive(), "Volumetric inflow rate (paper Sec. 3.4: 0.24 m³/h = 6.667e-5 m³/s)."),
      required_choice("fluid.outflow.face", {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"}, "The domain face the fluid leaves through."),
      choice("fluid.pressure_solver", {"multigrid", "conjugate_gradients", "cholmod"},
             "The pressure Poisson solve: conjugate gradients preconditioned by smoothed-aggregation algebraic multigrid "
             "or by Jacobi (both fall back to CHOLMOD when they stall), or CHOLMOD's Cholesky factorisation."),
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
    case ValueKind::NamePair: return "expected an array of 2 material names";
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
    std::string operator()(const NamePair& x) const { return "[" + (*this)(x[0]) + ", " + (*this)(x[1]) + "]"; }
  };
  return std::visit(Formatter{}, value);
}

}  // namespace millsim::scene
