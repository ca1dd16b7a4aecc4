#include "world.hpp"

#include "geometry/box_mesh.hpp"
#include "solver/coupling/particle_transfer.hpp"

#include <cmath>

namespace millsim::run {

namespace {

// Simple cubic lattice, spacing one diameter, x fastest: touching but never
// overlapping spheres. Scene validation has checked that the count fits.
coupling::InitialParticles lattice_particles(const scene::ParticleBlock& block, const scene::Material& material)
{
  coupling::InitialParticles p;
  const double d = 2 * block.radius;
  long long per_axis[3];
  for (int a = 0; a < 3; ++a)
    per_axis[a] = static_cast<long long>(std::floor((block.region.upper[a] - block.region.lower[a]) / d * (1 + 1e-9)));
  for (long long n = 0; n < block.count; ++n) {
    const long long i = n % per_axis[0], j = (n / per_axis[0]) % per_axis[1], k = n / (per_axis[0] * per_axis[1]);
    p.position.push_back({block.region.lower[0] + block.radius + d * i, block.region.lower[1] + block.radius + d * j,
                          block.region.lower[2] + block.radius + d * k});
    p.velocity.push_back(block.initial_velocity);
    p.radius.push_back(block.radius);
    p.density.push_back(material.density);
    p.material.push_back(block.material);
  }
  return p;
}

}  // namespace

World build_world(const scene::Scene& scene)
{
  World world;
  coupling::InitialParticles initial;
  if (scene.particles) initial = lattice_particles(*scene.particles, scene.materials[scene.particles->material]);
  world.particles = coupling::upload_particles(initial);
  if (scene.domain) {
    const auto& box = *scene.domain;
    world.walls.push_back(geometry::make_box_mesh("domain", Eigen::Vector3d(box.lower[0], box.lower[1], box.lower[2]),
                                                  Eigen::Vector3d(box.upper[0], box.upper[1], box.upper[2])));
  }
  return world;
}

}  // namespace millsim::run
