#pragma once
// Particles from the last complete frame of an earlier run
// (particles.restart_from): a bed inserted and settled once, then stirred in
// as many runs as wanted without settling it again.

#include "insertion.hpp"

namespace millsim::dem {

// Position, velocity, spin, radius and material (matched by name through the
// earlier run's scene.toml) of every particle, in id order, with the density
// and stiffness of this scene's materials. The report gives count, mass and
// solid volume; saved_time says which frame was read. Throws InputError naming
// particles.restart_from when the run has no complete frame, saved a material
// this scene lacks, or a particle lies outside this scene's domain, and naming
// particles.sizes when a saved diameter lies outside the size distribution.
Insertion load_saved_bed(const scene::Scene& scene);

}  // namespace millsim::dem
