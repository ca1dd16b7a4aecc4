#pragma once
// Whole-system reductions over the particle state: energies and momentum for
// the time series, and the failure detector's scan for non-finite values.

#include "motion_integration.hpp"

namespace millsim {

struct ParticleTotals {
  Real translational_kinetic_energy = 0;  // J, Σ ½ m v²
  Real rotational_kinetic_energy = 0;     // J, Σ ½ I ω²
  Real potential_energy = 0;              // J, Σ −m g·x (zero at the origin)
  Vector3 momentum{0, 0, 0};              // kg·m/s
  Real max_speed = 0;                     // m/s
};

ParticleTotals particle_totals(const ParticleState& state, const Vector3& gravity);

// Index of the lowest-numbered particle whose position or velocity is NaN or
// infinite, or -1 when all are finite.
int first_non_finite_particle(const ParticleState& state);

// Index of the lowest-numbered particle faster than `speed_limit`, or -1.
int first_particle_faster_than(const ParticleState& state, Real speed_limit);

}  // namespace millsim
