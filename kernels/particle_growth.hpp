#pragma once
// Growth of the spheres after a dense insertion (particles.initial_size_ratio):
// all radii scaled by one factor per step, positions and velocities
// unchanged.

#include "particle_state.hpp"

namespace millsim {

// r → f·r. Mass, inertia and stiffness factor follow, since they are formed
// from the radius (SolidMaterial): m → f³·m, I → f⁵·I (solid spheres of
// fixed density), and s → f·s when it is proportional to the radius
// (s = κ·K·r; a stiffness given directly stays).
void scale_particle_size(const ParticleState& state, Real factor);

}  // namespace millsim
