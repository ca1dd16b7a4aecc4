#pragma once
// Insertion of the grinding media at t = 0: diameters drawn from the scene's
// size distribution, placed on the sites of a face-centred cubic lattice so no
// two spheres overlap, in an order shuffled with the scene's seed. Host only,
// so `millsim check` can report what a run would insert.

#include "mesh_parts.hpp"
#include "solver/coupling/particle_transfer.hpp"
#include "solver/scene/scene.hpp"

#include <optional>

namespace millsim::dem {

struct InsertionReport {
  std::size_t count = 0;
  double mass = 0;              // kg, at full size
  double solid_volume = 0;      // m³
  double region_volume = 0;     // m³
  double packing_fraction = 0;  // solid volume / region volume
  std::size_t lattice_sites = 0;
  // For particles.restart_from: the time of the earlier run's frame read (s).
  std::optional<double> saved_time;
};

struct Insertion {
  coupling::InitialParticles particles;
  InsertionReport report;
};

// Throws InputError (naming particles.count or particles.mass) when the
// region holds fewer lattice sites than spheres are asked for. Sites whose
// sphere would cut a mesh part (at angle 0) are left out when `meshes` is given.
Insertion insert_particles(const scene::Scene& scene, const MeshClearance* meshes = nullptr);

}  // namespace millsim::dem
