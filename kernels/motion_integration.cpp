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

  // 1/m and 1/I of particle i.
  struct Inverses {
    Real mass, inertia;
  };
  KOKKOS_INLINE_FUNCTION Inverses inverses(const int i) const
  {
    const Real m = mass(i);
    return {Real(1) / m, Real(1) / sphere_inertia(m, position(i, 3))};
  }

  // Particle i's term of half_step_power_correction, |F|²/m + F·g + |T|²/I.
  KOKKOS_INLINE_FUNCTION Real power_term(const int i, const Inverses& inverse) const
  {
    Real f2 = 0, fg = 0, t2 = 0;
    for (int d = 0; d < 3; ++d) {
      f2 += force(i, d) * force(i, d);
      fg += force(i, d) * g[d];
      t2 += torque(i, d) * torque(i, d);
    }
    return f2 * inverse.mass + fg + t2 * inverse.inertia;
  }

  // The kick of particle i; returns its power term, from the forces it
  // applies (a caller that does not sum it leaves the compiler to drop it).
  KOKKOS_INLINE_FUNCTION Real operator()(const int i) const
  {
    const Inverses inverse = inverses(i);
    for (int d = 0; d < 3; ++d) {
      velocity(i, d) += tau * (force(i, d) * inverse.mass + g[d]);
      angular_velocity(i, d) += tau * torque(i, d) * inverse.inertia;
    }
    return power_term(i, inverse);
  }
};

// `body` (a kick, returning the particle's power term) over the particles,
// and with `power_correction` the sum of the terms in the same pass (one
// pass over the state fewer than summing apart).
template <class Body>
void kick_pass(const char* name, std::size_t n, const Body& body, Real* power_correction)
{
  if (!power_correction) {
    Kokkos::parallel_for(name, range(n), KOKKOS_LAMBDA(const int i) { body(i); });
    return;
  }
  Kokkos::parallel_reduce(
      name, range(n),
      KOKKOS_LAMBDA(const int i, Real& sum) { sum += body(i); },
      *power_correction);
}

}  // namespace

void half_kick(const ParticleState& state, const Vector3& gravity, Real time_step, Real* power_correction)
{
  const Kick kick(state, gravity, Real(0.5) * time_step);
  kick_pass("millsim::half_kick", state.size(), KOKKOS_LAMBDA(const int i) { return kick(i); }, power_correction);
}

void kick_and_drift(const ParticleState& state, const Vector3& gravity, Real time_step, bool with_deferred_half_kick,
                    Real* power_correction)
{
  // Without the deferred kick, the same operations as half_kick followed by
  // drift, so the two paths give the same bits.
  const Kick kick(state, gravity, with_deferred_half_kick ? time_step : Real(0.5) * time_step);
  const auto position = state.position;
  const auto velocity = state.velocity;
  kick_pass(
      "millsim::kick_and_drift", state.size(),
      KOKKOS_LAMBDA(const int i) {
        const Real term = kick(i);
        for (int d = 0; d < 3; ++d) position(i, d) += time_step * velocity(i, d);
        return term;
      },
      power_correction);
}

Real half_step_power_correction(const ParticleState& state, const Vector3& gravity)
{
  const Kick kick(state, gravity, 0);
  Real sum = 0;
  Kokkos::parallel_reduce(
      "millsim::half_step_power_correction", range(state.size()),
      KOKKOS_LAMBDA(const int i, Real& acc) { acc += kick.power_term(i, kick.inverses(i)); }, sum);
  return sum;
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
