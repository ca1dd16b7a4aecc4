#include "world.hpp"

#include "geometry/box_mesh.hpp"
#include "solver/dem/saved_bed.hpp"
#include "solver/coupling/particle_transfer.hpp"

namespace millsim::run {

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
  return world;
}

}  // namespace millsim::run
