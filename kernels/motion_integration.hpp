#pragma once
// Velocity-Verlet (kick-drift-kick) for translation and rotation. Second order
// and symplectic; exact for a constant force, which the ballistic test uses.
//   v(t+dt/2) = v(t) + dt/2 · (F/m + g)      half_kick
//   x(t+dt)   = x(t) + dt · v(t+dt/2)        drift
//   (forces recomputed at x(t+dt))
//   v(t+dt)   = v(t+dt/2) + dt/2 · (F/m + g) half_kick

#include "particle_state.hpp"

#include <array>

namespace millsim {

using Vector3 = std::array<Real, 3>;

// With `power_correction`, the kicks also set *power_correction to
// half_step_power_correction of the forces they apply, in the same pass.
void half_kick(const ParticleState& state, const Vector3& gravity, Real time_step, Real* power_correction = nullptr);
void drift(const ParticleState& state, Real time_step);
// half_kick then drift in one pass over the particles (the first half of a
// step). With `with_deferred_half_kick`, the closing half kick of the step
// before (which the caller skipped: nothing needed the full-step velocities)
// is applied in the same pass, v += Δt·(F/m + g) with the same forces: the
// leapfrog form of the same scheme, one pass over the particles fewer.
void kick_and_drift(const ParticleState& state, const Vector3& gravity, Real time_step, bool with_deferred_half_kick = false,
                    Real* power_correction = nullptr);
void clear_forces(const ParticleState& state);

// Σ_i (|F_i|²/m_i + F_i·g + |τ_i|²/I_i), W/s: the contact kernels evaluate
// the power of the contact forces at the half-step velocities v − ½·a·Δt that
// velocity Verlet has when the forces are computed; the power at the
// full-step velocities (what changes the kinetic energy to second order) is
// that minus ½·Δt times this sum (the energy balance of a run).
Real half_step_power_correction(const ParticleState& state, const Vector3& gravity);

}  // namespace millsim
