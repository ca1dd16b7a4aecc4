#pragma once
// Growth of the spheres after a dense insertion (particles.initial_size_ratio):
// all radii scaled by one factor per step, the other size-dependent fields
// with them, positions and velocities unchanged.

#include "particle_state.hpp"

namespace millsim {

// r → f·r, m → f³·m, I → f⁵·I (solid spheres of fixed density), and the
// stiffness factor → f·s when it is proportional to the radius (s = κ·K·r;
// a stiffness given directly stays).
void scale_particle_size(const ParticleState& state, Real factor, bool stiffness_with_radius);

}  // namespace millsim
