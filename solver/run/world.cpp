#include "world.hpp"

#include "geometry/box_mesh.hpp"
#include "solver/dem/saved_bed.hpp"
#include "solver/coupling/particle_transfer.hpp"
#include "solver/errors.hpp"
#include "solver/pfem/fluid_box.hpp"
#include "solver/pfem/revolved_chamber.hpp"
#include "solver/scene/scene_schema.hpp"

namespace millsim::run {

namespace {

Eigen::Vector3d vector(const scene::Vector3& v) { return {v[0], v[1], v[2]}; }

pfem::Fluid fluid_law(const scene::FluidSettings& f)
{
  return f.cross ? pfem::Fluid::cross(f.density, f.viscosity, f.viscosity_infinity, f.time_constant, f.rate_index)
                 : pfem::Fluid::newtonian(f.density, f.viscosity);
}

pfem::LinearSolver pressure_solver(const scene::FluidSettings& f)
{
  return f.pressure_solver == "cholmod"               ? pfem::LinearSolver::cholesky
         : f.pressure_solver == "conjugate_gradients" ? pfem::LinearSolver::conjugate_gradients
                                                      : pfem::LinearSolver::multigrid;
}

// The fluid filling the mill's chamber on fixed nodes, the agitator at
// rest until the run sets its speed.
std::unique_ptr<pfem::FluidDomain> build_mill_fluid(const scene::Scene& scene)
{
  const scene::FluidSettings& f = *scene.fluid;
  const pfem::RevolvedChamber chamber = pfem::hig5_chamber(dem::hig5_dimensions(*scene.mill));
  try {
    pfem::FluidDomainSettings settings;
    settings.alpha = f.alpha;
    settings.pressure_solver = pressure_solver(f);
    return pfem::chamber_domain(chamber, pfem::chamber_fluid(chamber, f.node_spacing), fluid_law(f), f.inflow_rate, settings);
  } catch (const std::invalid_argument& e) {
    throw InputError(InputIssue{scene.resolved.file, 0, "fluid.node_spacing", scene::format_value(f.node_spacing), e.what()});
  }
}

// The fluid's nodes filling its box, and the domain's six faces as its walls.
std::unique_ptr<pfem::FluidDomain> build_fluid(const scene::Scene& scene)
{
  const scene::FluidSettings& f = *scene.fluid;
  if (f.fills_mill) return build_mill_fluid(scene);
  pfem::FluidNodes nodes = pfem::fluid_box_nodes(vector(f.region.lower), vector(f.region.upper), f.node_spacing, vector(f.initial_velocity));
  const pfem::Fluid fluid = fluid_law(f);
  pfem::FluidDomainSettings settings;
  settings.alpha = f.alpha;
  settings.smoothing = f.smoothing;
  settings.free_surface_distance = f.free_surface_distance;
  settings.volume_correction = f.volume_correction;
  settings.drop_wall_tetrahedra = false;  // the walls are the faces of a box around the fluid
  settings.pressure_solver = pressure_solver(f);
  const Eigen::Vector3d lower = vector(scene.domain->lower), upper = vector(scene.domain->upper);
  // The faces for inflow and outflow are sections, not walls.
  const auto section = [&](const scene::BoxFace& face, double rate) {
    const Eigen::Vector3d inwards = (face.upper ? -1.0 : 1.0) * Eigen::Vector3d::Unit(face.axis);
    return pfem::FluidSection{face.upper ? upper : lower, inwards, rate};
  };
  if (f.inflow_face) settings.inflow = section(*f.inflow_face, f.inflow_rate);
  if (f.outflow_face) settings.outflow = section(*f.outflow_face, 0);
  for (const pfem::FluidWallPlane& wall : pfem::box_walls(lower, upper, f.slip_walls)) {
    const auto is = [&](const std::optional<pfem::FluidSection>& s) { return s && s->point == wall.point && s->normal == wall.normal; };
    if (!is(settings.inflow) && !is(settings.outflow)) settings.walls.push_back(wall);
  }
  if (f.eulerian) nodes.fixed.assign(nodes.size(), 1);
  const std::size_t count = nodes.size();
  return std::make_unique<pfem::FluidDomain>(std::move(nodes), std::vector<double>(count, f.node_spacing), fluid, settings);
}

}  // namespace

World build_world(const scene::Scene& scene)
{
  World world;
  world.meshes = dem::build_mesh_parts(scene);
  coupling::InitialParticles initial;
  if (scene.particles) {
    dem::Insertion insertion;
    if (scene.particles->restart_from) {
      insertion = dem::load_saved_bed(scene);
    } else {
      const dem::MeshClearance clearance(world.meshes.parts);
      insertion = dem::insert_particles(scene, world.meshes.parts.empty() ? nullptr : &clearance);
    }
    initial = std::move(insertion.particles);
    world.insertion = insertion.report;
  }
  world.particles = coupling::upload_particles(initial);
  if (scene.domain) {
    const auto& box = *scene.domain;
    world.walls.push_back(geometry::make_box_mesh("domain", Eigen::Vector3d(box.lower[0], box.lower[1], box.lower[2]),
                                                  Eigen::Vector3d(box.upper[0], box.upper[1], box.upper[2])));
  }
  if (scene.fluid) world.fluid = build_fluid(scene);
  return world;
}

}  // namespace millsim::run
