#include "motion_integration.hpp"

namespace millsim {

namespace {

// v += τ·(F/m + g), ω += τ·T/I for one particle (τ = ½Δt: a half kick).
// Spheres: the inertia tensor is isotropic, so Euler's equations reduce to
// dω/dt = T/I with no gyroscopic term.
struct Kick {
  View<Real* [4]> position;  // for the radius in column 3
  View<Real* [3]> velocity, angular_velocity, force, torque;
  ParticleMass mass;
  Real tau;  // s
  Real g[3];

  Kick(const ParticleState& state, const Vector3& gravity, Real duration)
      : position(state.position),
        velocity(state.velocity),
        angular_velocity(state.angular_velocity),
        force(state.force),
        torque(state.torque),
        mass(state),
        tau(duration),
        g{gravity[0], gravity[1], gravity[2]}
  {
  }

  KOKKOS_INLINE_FUNCTION void operator()(const int i) const
  {
    const Real r = position(i, 3), m = mass(i);
    const Real inv_mass = Real(1) / m;
    const Real inv_inertia = Real(1) / sphere_inertia(m, r);
    for (int d = 0; d < 3; ++d) {
      velocity(i, d) += tau * (force(i, d) * inv_mass + g[d]);
      angular_velocity(i, d) += tau * torque(i, d) * inv_inertia;
    }
  }
};

}  // namespace

void half_kick(const ParticleState& state, const Vector3& gravity, Real time_step)
{
  Kokkos::parallel_for("millsim::half_kick", range(state.size()), Kick(state, gravity, Real(0.5) * time_step));
}

void kick_and_drift(const ParticleState& state, const Vector3& gravity, Real time_step, bool with_deferred_half_kick)
{
  // Without the deferred kick, the same operations as half_kick followed by
  // drift, so the two paths give the same bits.
  const Kick kick(state, gravity, with_deferred_half_kick ? time_step : Real(0.5) * time_step);
  const auto position = state.position;
  const auto velocity = state.velocity;
  Kokkos::parallel_for(
      "millsim::kick_and_drift", range(state.size()), KOKKOS_LAMBDA(const int i) {
        kick(i);
        for (int d = 0; d < 3; ++d) position(i, d) += time_step * velocity(i, d);
      });
}

void drift(const ParticleState& state, Real time_step)
{
  const auto position = state.position;
  const auto velocity = state.velocity;
  Kokkos::parallel_for(
      "millsim::drift", range(state.size()), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; ++d) position(i, d) += time_step * velocity(i, d);
      });
}

void clear_forces(const ParticleState& state)
{
  Kokkos::deep_copy(state.force, Real(0));
  Kokkos::deep_copy(state.torque, Real(0));
}

}  // namespace millsim
